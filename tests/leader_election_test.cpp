// Leader election over a small deterministic network simulator: every
// broadcast goes to each other robot with its own loss draw and delay, and
// arrives only if sender and receiver share a cluster at delivery time.
#include "agent/leader_election.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

namespace rendezvous {
namespace {

using Clusters = std::vector<std::vector<int>>;
using ClusterSchedule = std::function<Clusters(double time_s)>;

struct NetworkOptions {
  int node_count = 5;
  double loss = 0.0;  // Per message and receiver.
  double min_delay_s = 0.0;
  double max_delay_s = 0.0;
  double step_s = 0.05;
  std::uint64_t seed = 1;
  LeaderElectionOptions election;
};

// A change of one robot's (leader, term), as histories compare them.
struct ElectionEvent {
  double time_s;
  int node;
  int leader;
  std::uint64_t term;
  bool operator==(const ElectionEvent& other) const {
    return std::tie(time_s, node, leader, term) ==
           std::tie(other.time_s, other.node, other.leader, other.term);
  }
};

class SimulatedNetwork {
 public:
  SimulatedNetwork(const NetworkOptions& options, ClusterSchedule clusters)
      : options_(options),
        clusters_(std::move(clusters)),
        random_(options.seed),
        booted_(options.node_count, true),
        crashed_(options.node_count, false),
        sent_(options.node_count, 0) {
    for (int id = 0; id < options.node_count; ++id) nodes_.emplace_back(id, options.election);
    recorded_.assign(options.node_count, {-1, 0});
  }

  // A robot that is off until Boot(): no ticks, nothing delivered to it.
  void PowerOff(int id) { booted_[id] = false; }
  void Boot(int id) { booted_[id] = true; }
  // A crashed robot stops ticking and receiving; what it already sent still arrives.
  void Crash(int id) { crashed_[id] = true; }
  // Loses every message from `from` to `to` delivered in [start_s, end_s).
  void BlockLink(int from, int to, double start_s, double end_s) {
    blocked_.push_back({from, to, start_s, end_s});
  }
  // Delivers `message` to `to` on the next step, whatever the clusters.
  void Inject(int to, const ElectionMessage& message) {
    in_flight_.emplace(std::make_pair(time_s(), sequence_++), Delivery{to, true, message});
  }

  double time_s() const { return static_cast<double>(step_) * options_.step_s; }
  const LeaderElection& node(int id) const { return nodes_[id]; }
  const std::vector<ElectionEvent>& history() const { return history_; }
  const std::vector<long>& sent() const { return sent_; }
  // The last heartbeat a robot sent.
  const ElectionMessage& last_heartbeat(int id) const { return last_heartbeat_.at(id); }

  void Step() {
    const double now = time_s();
    while (!in_flight_.empty() && in_flight_.begin()->first.first <= now + 1e-12) {
      const Delivery delivery = in_flight_.begin()->second;
      in_flight_.erase(in_flight_.begin());
      const int to = delivery.to;
      if (!booted_[to] || crashed_[to]) continue;
      if (!delivery.injected && !SameCluster(delivery.message.sender, to, now)) continue;
      if (Blocked(delivery.message.sender, to, now)) continue;
      nodes_[to].Receive(delivery.message, now);
    }
    for (int id = 0; id < options_.node_count; ++id) {
      if (!booted_[id] || crashed_[id]) continue;
      for (const ElectionMessage& message : nodes_[id].Tick(now)) Broadcast(id, message, now);
    }
    for (int id = 0; id < options_.node_count; ++id) {
      const std::pair<int, std::uint64_t> state{nodes_[id].leader().value_or(-1),
                                                nodes_[id].term()};
      if (state != recorded_[id]) {
        history_.push_back({now, id, state.first, state.second});
        recorded_[id] = state;
      }
    }
    ++step_;
  }

  void RunFor(double duration_s) {
    const double end = time_s() + duration_s;
    while (time_s() < end - 1e-9) Step();
  }

  // Steps until `done` holds (checked after each step); the time it first
  // held, or nullopt when `deadline_s` passed first.
  std::optional<double> RunUntil(const std::function<bool()>& done, double deadline_s) {
    while (time_s() <= deadline_s + 1e-9) {
      const double now = time_s();
      Step();
      if (done()) return now;
    }
    return std::nullopt;
  }

  bool SameCluster(int a, int b, double time) const {
    for (const std::vector<int>& cluster : clusters_(time)) {
      const bool has_a = std::count(cluster.begin(), cluster.end(), a) > 0;
      const bool has_b = std::count(cluster.begin(), cluster.end(), b) > 0;
      if (has_a || has_b) return has_a && has_b;
    }
    return false;
  }

 private:
  struct Delivery {
    int to;
    bool injected;
    ElectionMessage message;
  };

  struct BlockedLink {
    int from, to;
    double start_s, end_s;
  };

  bool Blocked(int from, int to, double now) const {
    return std::any_of(blocked_.begin(), blocked_.end(), [&](const BlockedLink& link) {
      return link.from == from && link.to == to && now >= link.start_s && now < link.end_s;
    });
  }

  void Broadcast(int from, const ElectionMessage& message, double now) {
    ++sent_[from];
    if (message.kind == ElectionMessage::Kind::kHeartbeat) last_heartbeat_[from] = message;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::uniform_real_distribution<double> delay(options_.min_delay_s, options_.max_delay_s);
    for (int to = 0; to < options_.node_count; ++to) {
      if (to == from) continue;
      // Both draws always happen, so a receiver's fate does not shift the others'.
      const bool lost = unit(random_) < options_.loss;
      const double delay_s = delay(random_);
      if (lost) continue;
      in_flight_.emplace(std::make_pair(now + delay_s, sequence_++), Delivery{to, false, message});
    }
  }

  NetworkOptions options_;
  ClusterSchedule clusters_;
  std::mt19937_64 random_;
  std::vector<LeaderElection> nodes_;
  std::vector<bool> booted_;
  std::vector<bool> crashed_;
  std::vector<BlockedLink> blocked_;
  std::vector<long> sent_;
  std::map<int, ElectionMessage> last_heartbeat_;
  // Keyed by (delivery time, send order): deterministic delivery order.
  std::map<std::pair<double, std::uint64_t>, Delivery> in_flight_;
  std::uint64_t sequence_ = 0;
  long step_ = 0;
  std::vector<std::pair<int, std::uint64_t>> recorded_;
  std::vector<ElectionEvent> history_;
};

ClusterSchedule Always(Clusters clusters) {
  return [clusters](double) { return clusters; };
}

// `before` until `switch_s`, then `after`.
ClusterSchedule SwitchAt(double switch_s, Clusters before, Clusters after) {
  return [=](double time_s) { return time_s < switch_s ? before : after; };
}

std::vector<int> Range(int first, int last) {
  std::vector<int> ids;
  for (int id = first; id <= last; ++id) ids.push_back(id);
  return ids;
}

// Whether every group has exactly one leader, its lowest id, and all members
// agree on (leader, term); with `check_members`, each member's membership is
// exactly its group.
bool Agreed(const SimulatedNetwork& network, const Clusters& groups, bool check_members = false) {
  for (const std::vector<int>& group : groups) {
    const int lowest = *std::min_element(group.begin(), group.end());
    const std::uint64_t term = network.node(lowest).term();
    std::vector<int> sorted = group;
    std::sort(sorted.begin(), sorted.end());
    int leaders = 0;
    for (int id : group) {
      const LeaderElection& node = network.node(id);
      if (node.leader() != lowest || node.term() != term) return false;
      if (node.is_leader()) ++leaders;
      if (check_members && node.members() != sorted) return false;
    }
    if (leaders != 1) return false;
  }
  return true;
}

// Broadcasts per robot per second over `duration_s` of `network` running.
double MessageRate(SimulatedNetwork& network, const std::vector<int>& ids, double duration_s) {
  long before = 0, after = 0;
  for (int id : ids) before += network.sent()[id];
  network.RunFor(duration_s);
  for (int id : ids) after += network.sent()[id];
  return static_cast<double>(after - before) / static_cast<double>(ids.size()) / duration_s;
}

TEST_CASE("leader election: a cluster of five without loss elects its lowest id within 3 s") {
  NetworkOptions options;
  options.node_count = 5;
  const Clusters all = {Range(0, 4)};
  SimulatedNetwork network(options, Always(all));
  const std::optional<double> agreed =
      network.RunUntil([&] { return Agreed(network, all, true); }, 3.0);
  REQUIRE(agreed.has_value());
  MESSAGE("5 robots, no loss: agreed on leader 0 at t = " << *agreed << " s, term "
                                                          << network.node(0).term());
  CHECK(network.node(0).is_leader());
  CHECK(network.node(0).term() == 1);  // One election, no retries.
  const double rate = MessageRate(network, Range(0, 4), 20.0);
  MESSAGE("steady state: " << rate << " messages per robot per second");
  CHECK(rate == doctest::Approx(1.0 / options.election.heartbeat_period_s).epsilon(0.05));
  CHECK(Agreed(network, all, true));
}

TEST_CASE(
    "leader election: with 30% loss and 0-0.3 s delay it converges to the lowest id and "
    "stays put") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    CAPTURE(seed);
    NetworkOptions options;
    options.node_count = 5;
    options.loss = 0.3;
    options.max_delay_s = 0.3;
    options.seed = seed;
    const Clusters all = {Range(0, 4)};
    SimulatedNetwork network(options, Always(all));
    const std::optional<double> agreed =
        network.RunUntil([&] { return Agreed(network, all); }, 10.0);
    REQUIRE(agreed.has_value());
    MESSAGE("seed " << seed << ": agreed at t = " << *agreed << " s, term "
                    << network.node(0).term());
    const std::size_t events = network.history().size();
    const std::uint64_t term = network.node(0).term();
    bool stable = true;
    for (int step = 0; step < 600; ++step) {  // 30 s.
      network.Step();
      stable = stable && Agreed(network, all) && network.node(0).term() == term;
    }
    CHECK(stable);
    CHECK(network.history().size() == events);  // Nobody even briefly lost the leader.
  }
}

TEST_CASE("leader election: after a split each part elects its own lowest id") {
  NetworkOptions options;
  options.node_count = 6;
  const double split_s = 5.0;
  const Clusters left_right = {Range(0, 2), Range(3, 5)};
  SimulatedNetwork network(options, SwitchAt(split_s, {Range(0, 5)}, left_right));
  network.RunFor(split_s);
  REQUIRE(Agreed(network, {Range(0, 5)}, true));
  const std::uint64_t term_before = network.node(0).term();
  const std::optional<double> agreed =
      network.RunUntil([&] { return Agreed(network, left_right); }, split_s + 10.0);
  REQUIRE(agreed.has_value());
  const double elapsed = *agreed - split_s;
  MESSAGE("split: {3, 4, 5} elected 3 " << elapsed << " s after the split");
  CHECK(elapsed <= options.election.peer_timeout_s + 3 * options.election.heartbeat_period_s);
  CHECK(network.node(3).is_leader());
  CHECK(network.node(3).term() > term_before);
  CHECK(network.node(0).term() == term_before);  // The side that kept its leader keeps its term.
  network.RunFor(options.election.peer_timeout_s);
  CHECK(Agreed(network, left_right, true));  // And memberships follow the split.
}

TEST_CASE("leader election: a merge of two led clusters keeps one leader, the lowest id") {
  NetworkOptions options;
  options.node_count = 4;
  options.loss = 0.1;
  options.max_delay_s = 0.1;
  const double merge_s = 5.0;
  const Clusters apart = {{0, 1}, {2, 3}};
  const Clusters merged = {Range(0, 3)};
  SimulatedNetwork network(options, SwitchAt(merge_s, apart, merged));
  SUBCASE("both at the same term") { network.RunFor(merge_s); }
  SUBCASE("the higher cluster at a newer term") {
    // 3 leads itself in term 1; 2 starts later and takes over in term 2.
    network.PowerOff(2);
    network.RunFor(2.0);
    network.Boot(2);
    network.RunFor(merge_s - 2.0);
    REQUIRE(network.node(2).term() > network.node(0).term());
  }
  REQUIRE(Agreed(network, apart));
  REQUIRE(network.node(2).is_leader());
  const std::uint64_t highest_before = std::max(network.node(0).term(), network.node(2).term());
  const std::optional<double> agreed =
      network.RunUntil([&] { return Agreed(network, merged); }, merge_s + 10.0);
  REQUIRE(agreed.has_value());
  MESSAGE("merge of {0, 1} and {2, 3}: one leader " << *agreed - merge_s << " s after, term "
                                                    << highest_before << " -> "
                                                    << network.node(0).term());
  CHECK_FALSE(network.node(2).is_leader());
  // Peers of the same term just adopt the lower leader; a newer term on the
  // other side makes 0 move everyone to one term above it.
  CHECK(network.node(0).term() >= highest_before);
  if (network.node(2).term() != network.node(0).term()) CHECK(network.node(0).term() > 1);
  network.RunFor(10.0);
  CHECK(Agreed(network, merged, true));
}

TEST_CASE("leader election: a lower id joining a led cluster takes over") {
  NetworkOptions options;
  options.node_count = 3;
  const double merge_s = 5.0;
  const Clusters apart = {{0}, {1, 2}};
  const Clusters merged = {Range(0, 2)};
  SimulatedNetwork network(options, SwitchAt(merge_s, apart, merged));
  SUBCASE("robot 0 starts up at the merge, not yet a leader") {
    network.PowerOff(0);
    network.RunFor(merge_s);
    REQUIRE(Agreed(network, {{1, 2}}));
    network.Boot(0);
  }
  SUBCASE("robot 0 led itself alone") {
    network.RunFor(merge_s);
    REQUIRE(Agreed(network, apart));
  }
  const std::uint64_t term_before = network.node(1).term();
  const std::optional<double> agreed =
      network.RunUntil([&] { return Agreed(network, merged, true); }, merge_s + 10.0);
  REQUIRE(agreed.has_value());
  MESSAGE("0 took over {1, 2} " << *agreed - merge_s << " s after meeting it");
  CHECK_FALSE(network.node(1).is_leader());
  CHECK(network.node(1).term() >= term_before);
  network.RunFor(5.0);
  CHECK(Agreed(network, merged, true));
}

TEST_CASE("leader election: survivors of a leader crash elect the next lowest id") {
  NetworkOptions options;
  options.node_count = 4;
  const double crash_s = 5.0;
  SUBCASE("no loss") {}
  SUBCASE("30% loss, 0-0.3 s delay") {
    options.loss = 0.3;
    options.max_delay_s = 0.3;
  }
  const Clusters all = {Range(0, 3)};
  const Clusters survivors = {Range(1, 3)};
  SimulatedNetwork network(options, Always(all));
  network.RunFor(crash_s);
  REQUIRE(Agreed(network, all));
  network.Crash(0);
  const std::optional<double> agreed =
      network.RunUntil([&] { return Agreed(network, survivors); }, crash_s + 10.0);
  REQUIRE(agreed.has_value());
  const double elapsed = *agreed - crash_s;
  MESSAGE("loss " << options.loss << ": robot 1 elected " << elapsed << " s after robot 0 crashed");
  // In heartbeat periods. Under loss, votes and the new leader's first
  // heartbeats need retries: over 300 seeds it took 2.4-5.7 s (median 3.4 s).
  const double allowance = options.loss > 0.0 ? 8.0 : 3.0;
  CHECK(elapsed <=
        options.election.peer_timeout_s + allowance * options.election.heartbeat_period_s);
  CHECK(network.node(1).is_leader());
}

TEST_CASE("leader election: a delayed message of an old term does not change the leader") {
  NetworkOptions options;
  options.node_count = 3;
  const Clusters all = {Range(0, 2)};
  SimulatedNetwork network(options, Always(all));
  network.RunFor(5.0);
  REQUIRE(Agreed(network, all));
  SUBCASE("a crashed leader's last heartbeat arrives after the re-election") {
    const ElectionMessage last_words = network.last_heartbeat(0);
    REQUIRE(last_words.leader == 0);
    network.Crash(0);
    const Clusters survivors = {{1, 2}};
    REQUIRE(network.RunUntil([&] { return Agreed(network, survivors); }, 15.0));
    const std::uint64_t term = network.node(1).term();
    network.Inject(1, last_words);
    network.Inject(2, last_words);
    // And a candidacy robot 0 sent for the very term the survivors then won.
    ElectionMessage late_candidacy = last_words;
    late_candidacy.kind = ElectionMessage::Kind::kCandidacy;
    late_candidacy.term = term;
    late_candidacy.candidate = 0;
    network.Inject(2, late_candidacy);
    bool undisturbed = true;
    for (int step = 0; step < 60; ++step) {
      network.Step();
      undisturbed =
          undisturbed && Agreed(network, survivors, true) && network.node(2).term() == term;
    }
    CHECK(undisturbed);
  }
  SUBCASE("an old leader's heartbeat from before a merge") {
    ElectionMessage stale;
    stale.kind = ElectionMessage::Kind::kHeartbeat;
    stale.sender = 1;
    stale.leader = 1;
    stale.term = network.node(0).term() - 1;
    const std::uint64_t term = network.node(0).term();
    network.Inject(2, stale);
    network.Inject(0, stale);
    bool undisturbed = true;
    for (int step = 0; step < 60; ++step) {
      network.Step();
      undisturbed = undisturbed && Agreed(network, all) && network.node(2).term() == term;
    }
    CHECK(undisturbed);
  }
}

TEST_CASE(
    "leader election: a follower that misses its leader a little longer than the timeout "
    "rejoins without a new term") {
  // In a cluster of two nobody else can refuse the follower's candidacy: the
  // leader's objection, within candidacy_min_duration_s, is what stops it.
  NetworkOptions options;
  options.node_count = 2;
  const Clusters pair = {{0, 1}};
  SimulatedNetwork network(options, Always(pair));
  network.RunFor(5.0);
  REQUIRE(Agreed(network, pair));
  const std::uint64_t term = network.node(0).term();
  network.BlockLink(0, 1, 5.0, 5.0 + options.election.peer_timeout_s + 0.4);
  bool lost_leader = false;
  for (int step = 0; step < 100; ++step) {
    network.Step();
    lost_leader = lost_leader || !network.node(1).leader();
  }
  CHECK(lost_leader);  // The blackout did outlast the timeout.
  CHECK(Agreed(network, pair, true));
  CHECK(network.node(0).term() == term);
  CHECK(network.node(1).term() == term);
}

// Partitions of `node_count` robots into up to three clusters: a new random
// one every `period_s` before `stable_s`, one fixed partition from then on.
ClusterSchedule RandomPartitions(int node_count, double period_s, double stable_s,
                                 std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::vector<Clusters> partitions;
  for (double t = 0.0; t < stable_s - 1e-9; t += period_s) partitions.emplace_back();
  partitions.emplace_back();  // The stable one.
  for (Clusters& clusters : partitions) {
    const int parts = std::uniform_int_distribution<int>(1, 3)(random);
    clusters.resize(parts);
    for (int id = 0; id < node_count; ++id) {
      clusters[std::uniform_int_distribution<int>(0, parts - 1)(random)].push_back(id);
    }
    clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                  [](const std::vector<int>& c) { return c.empty(); }),
                   clusters.end());
  }
  return [partitions, period_s, stable_s](double time_s) {
    if (time_s >= stable_s) return partitions.back();
    return partitions[std::min(static_cast<std::size_t>(time_s / period_s), partitions.size() - 2)];
  };
}

TEST_CASE(
    "leader election: after random merges and splits every cluster settles on its lowest "
    "id and its term stops growing") {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    CAPTURE(seed);
    NetworkOptions options;
    options.node_count = 7;
    options.loss = 0.2;
    options.max_delay_s = 0.2;
    options.seed = seed;
    const double stable_s = 40.0;
    const ClusterSchedule schedule = RandomPartitions(7, 3.0, stable_s, seed + 100);
    SimulatedNetwork network(options, schedule);
    network.RunFor(stable_s);
    const Clusters final_clusters = schedule(stable_s);
    const LeaderElectionOptions& election = options.election;
    const std::optional<double> agreed =
        network.RunUntil([&] { return Agreed(network, final_clusters); },
                         stable_s + election.peer_timeout_s + 6 * election.heartbeat_period_s);
    REQUIRE(agreed.has_value());
    // Robots of the former clusters time out; a leader may move its cluster to
    // one new term once more while they do.
    network.RunFor(election.peer_timeout_s + 2 * election.heartbeat_period_s);
    std::vector<std::uint64_t> terms;
    for (int id = 0; id < 7; ++id) terms.push_back(network.node(id).term());
    // In clusters of two or three at 20% loss, a follower that misses four
    // heartbeats in a row on every link to its leader drops it for a moment
    // (it stands, is refused, and rejoins in the same term).
    int leaderless = 0;
    const int steps = 400;  // 20 s.
    for (int step = 0; step < steps; ++step) {
      network.Step();
      for (int id = 0; id < 7; ++id) leaderless += network.node(id).leader() ? 0 : 1;
    }
    CHECK(Agreed(network, final_clusters));
    CHECK(leaderless <= steps * 7 / 100);
    std::vector<std::uint64_t> terms_later;
    for (int id = 0; id < 7; ++id) terms_later.push_back(network.node(id).term());
    CHECK(terms_later == terms);
  }
}

TEST_CASE("leader election: identical simulations give identical histories") {
  NetworkOptions options;
  options.node_count = 6;
  options.loss = 0.3;
  options.max_delay_s = 0.3;
  options.seed = 9;
  const ClusterSchedule schedule = RandomPartitions(6, 4.0, 30.0, 77);
  SimulatedNetwork first(options, schedule), second(options, schedule);
  first.RunFor(40.0);
  second.RunFor(40.0);
  CHECK(first.history().size() > 10);  // Merges and splits happened.
  CHECK(first.history() == second.history());
  CHECK(first.sent() == second.sent());
}

TEST_CASE("leader election: a lone robot leads itself") {
  NetworkOptions options;
  options.node_count = 1;
  SimulatedNetwork network(options, Always({{0}}));
  network.RunFor(options.election.startup_listen_s + options.election.candidacy_min_duration_s +
                 0.1);
  CHECK(network.node(0).leader() == 0);
  CHECK(network.node(0).is_leader());
  CHECK(network.node(0).term() == 1);
  CHECK(network.node(0).members() == std::vector<int>{0});
  network.RunFor(20.0);
  CHECK(network.node(0).term() == 1);
}

}  // namespace
}  // namespace rendezvous
