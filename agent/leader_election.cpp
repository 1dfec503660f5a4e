#include "agent/leader_election.h"

#include <algorithm>

namespace rendezvous {

LeaderElection::LeaderElection(int self_id, const LeaderElectionOptions& options)
    : self_id_(self_id), options_(options), members_{self_id} {}

std::vector<int> LeaderElection::LiveSet(double time_s) const {
  std::vector<int> live{self_id_};
  for (const auto& [id, peer] : peers_) {
    if (time_s - peer.last_heard_s <= options_.peer_timeout_s) live.push_back(id);
  }
  if (leader_ && *leader_ != self_id_ && time_s - leader_heard_s_ <= options_.peer_timeout_s) {
    live.push_back(*leader_);
  }
  std::sort(live.begin(), live.end());
  live.erase(std::unique(live.begin(), live.end()), live.end());
  return live;
}

bool LeaderElection::LeadershipSettled(double time_s) const {
  for (const auto& [id, peer] : peers_) {
    if (time_s - peer.last_heard_s > options_.peer_timeout_s) continue;
    if (peer.term > term_) return false;
    if (peer.term == term_ && peer.conflict_since_s &&
        time_s - *peer.conflict_since_s >= 2.0 * options_.heartbeat_period_s) {
      return false;
    }
  }
  return true;
}

void LeaderElection::Start(double time_s) {
  start_time_s_ = time_s;
  next_heartbeat_s_ = time_s;  // Announce ourselves at once.
}

ElectionMessage LeaderElection::MakeMessage(ElectionMessage::Kind kind, double time_s) const {
  ElectionMessage message;
  message.kind = kind;
  message.sender = self_id_;
  message.term = term_;
  message.leader = leader_.value_or(-1);
  if (leader_ && *leader_ != self_id_) {
    message.leader_age_s = leader_heard_directly_s_ ? time_s - *leader_heard_directly_s_
                                                    : ElectionMessage::kNeverHeard;
  }
  return message;
}

void LeaderElection::Receive(const ElectionMessage& message, double time_s) {
  if (!start_time_s_) Start(time_s);
  if (message.sender == self_id_ || message.sender < 0) return;
  // A message of an older term is stale (delayed, or from a robot that has
  // not caught up yet): it must not even count as a sign of life, or a
  // delayed heartbeat of a crashed leader would bring it back. A robot that
  // lags behind catches up from our heartbeats, or, if it is the lowest id,
  // by standing for a newer term than ours.
  if (message.term < term_) return;
  // A candidacy or vote for our own term or an older one is over: decided or
  // outbid, possibly sent by a robot that has crashed since.
  if (message.kind != ElectionMessage::Kind::kHeartbeat && message.term == term_) return;
  peers_[message.sender].last_heard_s = time_s;
  // A vote carries the term we proposed ourselves: it must not make us outbid it.
  if (message.kind != ElectionMessage::Kind::kVote) {
    highest_term_seen_ = std::max(highest_term_seen_, message.term);
  }
  if (leader_ && message.sender == *leader_) {
    leader_heard_directly_s_ = time_s;
    leader_heard_s_ = time_s;
  }
  switch (message.kind) {
    case ElectionMessage::Kind::kHeartbeat:
      HandleHeartbeat(message, time_s);
      break;
    case ElectionMessage::Kind::kCandidacy:
      HandleCandidacy(message, time_s);
      break;
    case ElectionMessage::Kind::kVote:
      if (message.candidate == self_id_ && candidacy_term_ == message.term) {
        votes_.insert(message.sender);
      }
      break;
  }
}

void LeaderElection::HandleHeartbeat(const ElectionMessage& message, double time_s) {
  Peer& peer = peers_[message.sender];
  // Delivery may reorder; a robot's term never decreases, so keep the newest.
  if (message.term >= peer.term) {
    const bool conflict = message.leader >= 0 && message.leader != self_id_;
    if (!conflict || message.term != peer.term) peer.conflict_since_s.reset();
    if (conflict && !peer.conflict_since_s) peer.conflict_since_s = time_s;
    peer.term = message.term;
    peer.leader = message.leader;
  }
  const bool claims_leadership = message.leader == message.sender;
  if (leader_ && *leader_ == message.sender && !claims_leadership) {
    leader_.reset();  // Our leader stepped down.
  }
  if (claims_leadership) {
    // Older terms were filtered out in Receive; the same term with another
    // leader is a merge of two clusters, where the lower id wins.
    if (message.sender == LowestLive(time_s)) {
      leader_ = message.sender;
      term_ = message.term;
      leader_heard_directly_s_ = time_s;
      leader_heard_s_ = time_s;
      candidacy_term_.reset();
      votes_.clear();
    }
  } else if (message.leader >= 0 && message.leader != self_id_ && message.leader_age_s >= 0.0) {
    // A follower heard its leader that long ago. Only direct hearings are
    // reported, so reports cannot keep a crashed leader alive in a loop; the
    // delay makes them look up to one delivery delay fresher, which only
    // slows detection.
    const double heard_s = time_s - std::min(message.leader_age_s, ElectionMessage::kNeverHeard);
    if (time_s - heard_s > options_.peer_timeout_s) return;
    if (leader_ == message.leader && message.term == term_) {
      // Our leader is alive even if its own heartbeats to us were lost.
      leader_heard_s_ = std::max(leader_heard_s_, heard_s);
    } else if ((message.term > term_ || (message.term == term_ && !leader_)) &&
               message.leader <= LowestLive(time_s)) {
      // It won that term (followers follow only leaders they heard claim it)
      // and is the lowest robot we know of: follow it too.
      leader_ = message.leader;
      term_ = message.term;
      leader_heard_directly_s_.reset();
      leader_heard_s_ = heard_s;
      candidacy_term_.reset();
      votes_.clear();
    }
  }
}

void LeaderElection::HandleCandidacy(const ElectionMessage& message, double time_s) {
  if (message.sender > self_id_) object_ = true;
  if (message.candidate != message.sender) return;
  heard_candidacy_term_ = message.term;
  heard_candidate_ = message.sender;
  voted_ = false;
  MaybeVote(time_s, /*again=*/true);
}

void LeaderElection::MaybeVote(double time_s, bool again) {
  if (heard_candidate_ < 0 || heard_candidacy_term_ <= term_) return;
  if (voted_ && !again) return;
  if (LowestLive(time_s) != heard_candidate_) return;
  ElectionMessage vote = MakeMessage(ElectionMessage::Kind::kVote, time_s);
  vote.term = heard_candidacy_term_;
  vote.candidate = heard_candidate_;
  outbox_.push_back(vote);
  voted_ = true;
}

void LeaderElection::Stand(double time_s, std::vector<ElectionMessage>& out) {
  if (!candidacy_term_) candidacy_start_s_ = time_s;  // Outbidding keeps the clock.
  candidacy_term_ = std::max(highest_term_seen_, term_) + 1;
  votes_.clear();
  ElectionMessage candidacy = MakeMessage(ElectionMessage::Kind::kCandidacy, time_s);
  candidacy.term = *candidacy_term_;
  candidacy.candidate = self_id_;
  out.push_back(candidacy);
  next_candidacy_s_ = time_s + options_.candidacy_period_s;
}

std::vector<ElectionMessage> LeaderElection::Tick(double time_s) {
  if (!start_time_s_) Start(time_s);
  std::vector<ElectionMessage> out;
  out.swap(outbox_);

  // Keep the leader only while it is alive, the lowest id we know and (for
  // ourselves) nobody lower is around.
  if (leader_) {
    if (*leader_ != self_id_ && time_s - leader_heard_s_ > options_.peer_timeout_s) {
      leader_.reset();
    } else if (LowestLive(time_s) != *leader_) {
      leader_.reset();
    }
  }

  // Keeps a period that is a multiple of the tick on schedule despite
  // rounding in the caller's clock.
  constexpr double kClockTolerance = 1e-9;
  bool announce = false;
  if (LowestLive(time_s) == self_id_) {
    if (candidacy_term_ && highest_term_seen_ >= *candidacy_term_) {
      Stand(time_s, out);  // Someone is already at our proposed term; outbid it.
    } else if (!candidacy_term_ && (!is_leader() || !LeadershipSettled(time_s)) &&
               time_s + kClockTolerance >= *start_time_s_ + options_.startup_listen_s) {
      Stand(time_s, out);
    }
    if (candidacy_term_) {
      const std::vector<int> live = LiveSet(time_s);
      const bool all_voted = std::all_of(live.begin(), live.end(), [this](int id) {
        return id == self_id_ || votes_.count(id) > 0;
      });
      const bool waited =
          is_leader() || live.size() > 1 ||
          time_s + kClockTolerance >= candidacy_start_s_ + options_.candidacy_min_duration_s;
      if (all_voted && waited) {
        leader_ = self_id_;
        term_ = *candidacy_term_;
        highest_term_seen_ = std::max(highest_term_seen_, term_);
        candidacy_term_.reset();
        votes_.clear();
        announce = true;
      } else if (time_s + kClockTolerance >= next_candidacy_s_) {
        ElectionMessage candidacy = MakeMessage(ElectionMessage::Kind::kCandidacy, time_s);
        candidacy.term = *candidacy_term_;
        candidacy.candidate = self_id_;
        out.push_back(candidacy);
        next_candidacy_s_ = time_s + options_.candidacy_period_s;
      }
    }
  } else {
    candidacy_term_.reset();
    votes_.clear();
  }

  // A candidacy refused because a lower id still looked alive gets our vote
  // as soon as that id times out, without waiting for the candidate to re-ask.
  MaybeVote(time_s, /*again=*/false);
  out.insert(out.end(), outbox_.begin(), outbox_.end());
  outbox_.clear();

  if (announce || object_ || time_s + kClockTolerance >= next_heartbeat_s_) {
    out.push_back(MakeMessage(ElectionMessage::Kind::kHeartbeat, time_s));
    next_heartbeat_s_ = time_s + options_.heartbeat_period_s;
    object_ = false;
  }

  members_ = LiveSet(time_s);
  for (auto it = peers_.begin(); it != peers_.end();) {
    if (time_s - it->second.last_heard_s > options_.peer_timeout_s) {
      it = peers_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

}  // namespace rendezvous
