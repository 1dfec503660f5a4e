// Leader election by consensus inside a cluster of robots (the robots that can
// currently talk, possibly over several hops). The paper's authors pick the
// lowest robot index as leader; here that choice comes out of a real
// message-passing protocol, so the same state machine can run over the
// in-process bus and over DDS, with loss, delay, merges, splits and crashes.
// Nothing here reads cluster membership from the simulator: a robot knows only
// what it has heard.
//
// Protocol (every message is a broadcast that the transport delivers to the
// sender's current cluster, or loses):
//  - Heartbeats every heartbeat_period_s carry the sender's (term, leader) and
//    how long ago it last heard its leader directly. A peer is alive while
//    heard within peer_timeout_s; the leader is also kept alive by fresh
//    reports of followers that do hear it, so loss on one link does not
//    depose it.
//  - A message of a term older than the receiver's is stale and ignored
//    entirely, not even taken as a sign of life: a delayed heartbeat of a
//    crashed leader cannot bring it back. So is a candidacy or vote for the
//    receiver's own term (that election is over).
//  - A robot's designated candidate is the lowest id among itself and its live
//    peers. A designated robot that leads no settled term stands: it proposes
//    term = highest term heard + 1, re-sent every candidacy_period_s. A
//    proposal changes nobody's term; a term takes effect only when won, so a
//    robot that wrongly thinks itself lowest (it lost some heartbeats) stands,
//    is refused, and rejoins with nothing changed. A lower robot that hears
//    the candidacy heartbeats at once, to object.
//  - A robot votes for a candidacy newer than its term whose candidate is the
//    lowest id it knows alive (also later, as soon as a lower id times out).
//    The candidate wins once every live peer has voted for that term (alone:
//    after candidacy_min_duration_s), then leads it and heartbeats at once.
//  - A robot adopts (term, leader) from the leader's own heartbeat when the
//    term is not older than its own and the leader is the lowest id it knows
//    alive; also from a follower's fresh report (a follower only follows a
//    leader it heard claim that term), so a lost heartbeat does not keep it
//    out of a new term. It drops its leader when the leader times out, stops
//    claiming to lead, or a lower id is alive; a leader that hears a lower
//    live id steps down.
//  - The lowest robot also stands while it leads when a peer reports a newer
//    term, or another leader in its term for two heartbeat periods (a merge;
//    peers of the same term usually just adopt it): the whole cluster then
//    moves to one new term. Under stable links only the lowest id wins, once,
//    so terms stay bounded.
// Deterministic: time is an argument, never read; no randomness.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

namespace rendezvous {

struct LeaderElectionOptions {
  double heartbeat_period_s = 0.5;
  double peer_timeout_s = 2.0;  // A peer not heard from this long is gone.
  // A freshly started robot listens this long before it may stand, so that it
  // knows its neighbours and does not win a term it would have to undo.
  double startup_listen_s = 1.0;
  // Candidacies are re-sent this often until won: a lost candidacy or vote
  // only delays the election. Shorter than the heartbeat period because
  // elections are rare and short.
  double candidacy_period_s = 0.25;
  // A robot that stands alone (no live peer, so nobody to refuse it) wins no
  // sooner than this after standing: a lower robot that only seemed gone (its
  // heartbeats were lost, e.g. in a cluster of two) gets time to object before
  // a new term is created that it would have to undo. With peers, their votes
  // are the check.
  double candidacy_min_duration_s = 1.0;
};

// A plain, fixed-size value type; mapped 1:1 to an IDL struct for DDS.
struct ElectionMessage {
  enum class Kind : std::uint8_t { kHeartbeat, kCandidacy, kVote };
  Kind kind = Kind::kHeartbeat;
  int sender = -1;
  // Heartbeat: the sender's term. Candidacy: the proposed term. Vote: the
  // term of the candidacy voted for.
  std::uint64_t term = 0;
  int leader = -1;     // The sender's current leader, -1 if none.
  int candidate = -1;  // Candidacy: the sender. Vote: who the vote is for.
  // Heartbeat: seconds since the sender last heard its leader directly (0 for
  // the leader itself, kNeverHeard if it only knows it from others); lets
  // robots that missed the leader's own heartbeats keep it alive or adopt it.
  // A duration, so robots need no common clock.
  double leader_age_s = 0.0;
  static constexpr double kNeverHeard = 1e9;
};

class LeaderElection {
 public:
  LeaderElection(int self_id, const LeaderElectionOptions& options);

  // Handles one delivered message. Times passed to Receive and Tick must not
  // decrease.
  void Receive(const ElectionMessage& message, double time_s);
  // Advances the state machine to time_s; returns the messages to broadcast now.
  std::vector<ElectionMessage> Tick(double time_s);

  int self_id() const { return self_id_; }
  std::optional<int> leader() const {
    return leader_;
  }  // The agreed leader, nullopt while electing.
  bool is_leader() const { return leader_ == self_id_; }
  std::uint64_t term() const { return term_; }  // The leader's term, or the last one followed.
  bool standing() const { return candidacy_term_.has_value(); }
  // As of the last Tick: self, the peers heard within peer_timeout_s and the
  // leader while its followers' reports keep it alive; sorted.
  std::vector<int> members() const { return members_; }

 private:
  struct Peer {
    double last_heard_s = 0.0;
    // From its latest heartbeat: the sender's term and leader (-1 if none).
    std::uint64_t term = 0;
    int leader = -1;
    // Since when it has reported our term with another leader. A peer that
    // hears our heartbeat adopts us in that term, so only a conflict that
    // outlasts its next heartbeats calls for a new term; a report sent just
    // before it adopted us does not.
    std::optional<double> conflict_since_s;
  };

  // Sorted live ids at time_s, self included.
  std::vector<int> LiveSet(double time_s) const;
  int LowestLive(double time_s) const { return LiveSet(time_s).front(); }
  // A leader's term is settled when no live peer reports a newer term or
  // another leader in the same term.
  bool LeadershipSettled(double time_s) const;
  void Start(double time_s);
  void Stand(double time_s, std::vector<ElectionMessage>& out);
  void HandleHeartbeat(const ElectionMessage& message, double time_s);
  void HandleCandidacy(const ElectionMessage& message, double time_s);
  // Votes for the newest candidacy heard if its candidate is now the lowest
  // live id; `again` votes even when already voted (the candidate re-asked).
  void MaybeVote(double time_s, bool again);
  ElectionMessage MakeMessage(ElectionMessage::Kind kind, double time_s) const;

  int self_id_;
  LeaderElectionOptions options_;
  std::optional<double> start_time_s_;
  std::uint64_t term_ = 0;
  std::uint64_t highest_term_seen_ = 0;
  std::optional<int> leader_;
  // Unset while the leader is known only from its followers' reports.
  std::optional<double> leader_heard_directly_s_;
  double leader_heard_s_ = 0.0;  // Directly or through a follower's report.
  std::map<int, Peer> peers_;

  // Own candidacy.
  std::optional<std::uint64_t> candidacy_term_;
  std::set<int> votes_;
  double next_candidacy_s_ = 0.0;
  double candidacy_start_s_ = 0.0;
  // The newest candidacy of another robot, and whether it has our vote.
  std::uint64_t heard_candidacy_term_ = 0;
  int heard_candidate_ = -1;
  bool voted_ = false;

  double next_heartbeat_s_ = 0.0;
  bool object_ = false;                  // A higher robot stands: heartbeat on the next Tick.
  std::vector<ElectionMessage> outbox_;  // Votes decided in Receive, sent on the next Tick.
  std::vector<int> members_;
};

}  // namespace rendezvous
