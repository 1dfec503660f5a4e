#include <doctest/doctest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "simulator/world/communication_links.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

using Links = std::vector<std::pair<int, int>>;
using Clusters = std::vector<std::vector<int>>;

// Two 1.5 x 1.5 m rooms side by side, split by a 0.5 m wall at x in [2.0, 2.5].
GroundTruthMap TwoRoomsSplitByAWall() {
  return testing::WorldFromText({"#########",
                                 "#...#...#",
                                 "#...#...#",
                                 "#...#...#",
                                 "#########"},
                                0.5);
}

TEST_CASE("communication links: robots 2 m apart in one room are linked") {
  const GroundTruthMap room = testing::ClosedRoom();
  CHECK(ComputeLinks(room, {{1.5, 3.0}, {3.5, 3.0}}, LinkOptions{}) == Links{{0, 1}});
}

TEST_CASE("communication links: robots 3 m apart are out of range even in sight") {
  const GroundTruthMap room = testing::ClosedRoom();
  CHECK(ComputeLinks(room, {{1.5, 3.0}, {4.5, 3.0}}, LinkOptions{}).empty());
  LinkOptions longer;
  longer.range_m = 3.1;
  CHECK(ComputeLinks(room, {{1.5, 3.0}, {4.5, 3.0}}, longer) == Links{{0, 1}});
}

TEST_CASE("communication links: a wall between robots in range blocks the link unless LOS is off") {
  const GroundTruthMap map = TwoRoomsSplitByAWall();
  const std::vector<Point2> positions = {{1.25, 1.25}, {3.25, 1.25}};
  CHECK(ComputeLinks(map, positions, LinkOptions{}).empty());
  LinkOptions through_walls;
  through_walls.require_line_of_sight = false;
  CHECK(ComputeLinks(map, positions, through_walls) == Links{{0, 1}});
}

TEST_CASE("communication links: a chain whose ends are out of range forms one cluster") {
  const GroundTruthMap room = testing::ClosedRoom();
  const Links links = ComputeLinks(room, {{1.0, 3.0}, {3.0, 3.0}, {5.0, 3.0}}, LinkOptions{});
  // 0 and 2 are 4 m apart: only the relay through 1 joins them.
  CHECK(links == Links{{0, 1}, {1, 2}});
  CHECK(ComputeClusters(3, links) == Clusters{{0, 1, 2}});
}

TEST_CASE("communication links: an unlinked robot is a cluster of its own") {
  const GroundTruthMap room = testing::ClosedRoom();
  const Links links = ComputeLinks(room, {{1.0, 1.0}, {5.0, 5.0}, {1.5, 1.0}}, LinkOptions{});
  CHECK(links == Links{{0, 2}});
  CHECK(ComputeClusters(3, links) == Clusters{{0, 2}, {1}});
  CHECK(ComputeClusters(2, {}) == Clusters{{0}, {1}});
  CHECK(ComputeClusters(0, {}).empty());
}

TEST_CASE("communication links: clusters are sorted and do not depend on the order of links") {
  // 4 ties 0 to 2, 3 ties 1 to 5, and no link joins the two groups; 6 has none.
  Links links = {{2, 4}, {1, 3}, {0, 4}, {3, 5}};
  const Clusters expected = {{0, 2, 4}, {1, 3, 5}, {6}};
  CHECK(ComputeClusters(7, links) == expected);
  std::reverse(links.begin(), links.end());
  CHECK(ComputeClusters(7, links) == expected);
  std::swap(links[0], links[2]);
  CHECK(ComputeClusters(7, links) == expected);
  // Merging two sets through their highest members still yields ascending members.
  CHECK(ComputeClusters(5, {{3, 4}, {1, 4}, {0, 2}}) == Clusters{{0, 2}, {1, 3, 4}});
}

}  // namespace
}  // namespace rendezvous
