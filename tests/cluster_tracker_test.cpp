// The simulator's clusters (simulator/world/cluster_tracker.h): links need range
// and line of sight, survive short breaks, and split; the authors' model.
#include "simulator/world/cluster_tracker.h"

#include <doctest/doctest.h>

#include <vector>

#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

TEST_CASE("clusters: robots out of range or sight stay apart, and a split is recorded") {
  const GroundTruthMap world = testing::LoopCorridor();
  LinkOptions no_hold;
  no_hold.hold_s = 0.0;
  ClusterTracker tracker(2, no_hold);
  const ClusterUpdate first = tracker.Update(0.0, world, {{4.0, 1.5}, {6.0, 1.5}});
  CHECK(first.meetings == std::vector<std::pair<int, int>>{{0, 1}});
  REQUIRE(tracker.clusters().size() == 1u);
  // Around the block: no line of sight.
  const ClusterUpdate second = tracker.Update(0.5, world, {{4.0, 1.5}, {18.5, 7.0}});
  CHECK(second.meetings.empty());
  CHECK(tracker.clusters() == std::vector<std::vector<int>>{{0}, {1}});
  REQUIRE(tracker.events().size() == 2u);
  CHECK(tracker.events()[0].kind == ClusterEventKind::kMerge);
  CHECK(tracker.events()[1].kind == ClusterEventKind::kSplit);
  CHECK(tracker.largest_cluster_size() == 1);
  CHECK(*tracker.cluster_times_s()[1] == 0.0);
  // In range (2 m) but a wall between: no link either.
  tracker.Update(1.0, world, {{4.0, 1.5}, {4.0, 3.6}});
  CHECK(tracker.clusters().size() == 2u);
}

TEST_CASE("clusters: a link survives a break of up to hold_s, but a new link needs range and sight") {
  const GroundTruthMap world = testing::LoopCorridor();
  LinkOptions options;
  options.hold_s = 1.0;
  ClusterTracker tracker(3, options);
  const std::vector<Point2> together = {{4.0, 1.5}, {6.0, 1.5}, {18.5, 7.0}};
  const std::vector<Point2> apart = {{4.0, 1.5}, {8.0, 1.5}, {18.5, 7.0}};  // 4 m: out of range.
  tracker.Update(0.0, world, together);
  REQUIRE(tracker.clusters() == std::vector<std::vector<int>>{{0, 1}, {2}});
  // Apart for 1 s (two link periods): still one cluster, no split.
  CHECK(tracker.Update(0.5, world, apart).links == std::vector<std::pair<int, int>>{{0, 1}});
  CHECK(tracker.Update(1.0, world, apart).links == std::vector<std::pair<int, int>>{{0, 1}});
  CHECK(tracker.clusters() == std::vector<std::vector<int>>{{0, 1}, {2}});
  // Back in range renews the link; held again for 1 s from there.
  tracker.Update(1.5, world, together);
  tracker.Update(2.5, world, apart);
  CHECK(tracker.clusters() == std::vector<std::vector<int>>{{0, 1}, {2}});
  CHECK(tracker.events().size() == 1u);
  // Apart for longer: the split comes 1.5 s after the link was last up.
  tracker.Update(3.0, world, apart);
  CHECK(tracker.clusters() == std::vector<std::vector<int>>{{0}, {1}, {2}});
  REQUIRE(tracker.events().size() == 2u);
  CHECK(tracker.events()[1].kind == ClusterEventKind::kSplit);
  CHECK(tracker.events()[1].time_s == 3.0);
  // A robot that is gone (present false) loses its held links at once.
  tracker.Update(3.5, world, together);
  const ClusterUpdate gone = tracker.Update(4.0, world, together, {true, false, true});
  CHECK(gone.links.empty());
  CHECK(tracker.clusters() == std::vector<std::vector<int>>{{0}, {1}, {2}});
  // Never linked: a robot that comes within 4 m but not 2.7 m gets no link.
  const ClusterUpdate near = tracker.Update(4.5, world, {{4.0, 1.5}, {7.0, 1.5}, {18.5, 7.0}});
  CHECK(near.links.empty());
}

TEST_CASE("clusters: the authors' model links leaders only, with a range that grows with the cluster, and never splits") {
  const GroundTruthMap world = testing::LoopCorridor();
  LinkOptions options;
  options.model = ClusterModel::kAuthors;
  ClusterTracker tracker(3, options);
  // 0 and 1 meet at 2 m; 2 is 3.3 m from 1 but 4.4 m from 0, the leader.
  tracker.Update(0.0, world, {{4.0, 1.5}, {6.0, 1.5}, {9.3, 1.5}});
  REQUIRE(tracker.clusters() == std::vector<std::vector<int>>{{0, 1}, {2}});
  // Leader 0's range with two robots is 2.7 * sqrt((2 + pi) / pi) = 3.46 m.
  tracker.Update(0.5, world, {{4.0, 1.5}, {6.0, 1.5}, {7.2, 1.5}});  // 3.2 m from 0.
  CHECK(tracker.clusters() == std::vector<std::vector<int>>{{0, 1, 2}});
  // Apart, around the block: still one cluster, no split recorded.
  const ClusterUpdate later = tracker.Update(60.0, world, {{4.0, 1.5}, {18.5, 7.0}, {18.5, 12.0}});
  CHECK(later.links.size() == 2u);
  CHECK(tracker.clusters() == std::vector<std::vector<int>>{{0, 1, 2}});
  for (const ClusterEvent& event : tracker.events()) CHECK(event.kind == ClusterEventKind::kMerge);
  // A lone pair at 3 m: the plain range 2.7 m, no link.
  ClusterTracker fresh(2, options);
  fresh.Update(0.0, world, {{4.0, 1.5}, {7.0, 1.5}});
  CHECK(fresh.clusters().size() == 2u);
}

}  // namespace
}  // namespace rendezvous
