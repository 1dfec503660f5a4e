#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "agent/occupancy_map.h"
#include "agent/relative_pose.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

constexpr double kDegree = M_PI / 180.0;

// A 10 x 6 m floor: a left room, a door at x in [4.0, 4.5], y in [3.0, 3.5],
// and a right room with a pillar box that only a robot inside sees well.
GroundTruthMap TwoRoomFloor() {
  return testing::WorldFromText({"####################",
                                 "#.......#..........#",
                                 "#.......#..........#",
                                 "#.......#...####...#",
                                 "#.......#...#..#...#",
                                 "#..............#...#",
                                 "#.......#...####...#",
                                 "#.......#..........#",
                                 "#.......#..........#",
                                 "#.......#..........#",
                                 "#.......#..........#",
                                 "####################"},
                                0.5);
}

// Each robot's map frame is its start pose in the world; B's frame is
// {3.0, -1.0, 0.6} in A's.
const Pose2 kFrameA{0.7, 0.9, 0.25};
const Pose2 kBInA{3.0, -1.0, 0.6};
Pose2 FrameB() { return kFrameA * kBInA; }

// Scans `world` from `poses` (world frame) into a map kept in `frame`.
OccupancyMap Explore(const GroundTruthMap& world, const Pose2& frame,
                     const std::vector<Pose2>& poses, unsigned seed) {
  OccupancyMap map(OccupancyMapOptions{});
  std::mt19937_64 rng(seed);
  for (const Pose2& pose : poses) {
    REQUIRE(world.IsFree(pose.position()));
    map.IntegrateScan(frame.inverse() * pose, SimulateScan(world, pose, LidarOptions{}, rng));
  }
  return map;
}

OccupancyMap ExploreLeftRoom(const GroundTruthMap& world) {
  return Explore(world, kFrameA, {{2.0, 3.0, 0.0}, {3.0, 4.6, 1.0}, {1.2, 1.2, -2.0}}, 1);
}

OccupancyMap ExploreRightRoom(const GroundTruthMap& world) {
  return Explore(world, FrameB(), {{7.2, 1.4, 0.4}, {9.0, 4.0, 2.0}, {5.2, 4.8, -1.0}}, 2);
}

// The cell of `map` (kept in `frame`) under the world point.
CellIndex CellUnder(const OccupancyMap& map, const Pose2& frame, const Point2& world_point) {
  return map.CellOf(frame.inverse() * world_point);
}

bool KnownWithNeighbours(const OccupancyMap& map, const CellIndex& cell) {
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (!map.IsKnown({cell.x + dx, cell.y + dy})) return false;
    }
  }
  return true;
}

bool OccupiedNear(const OccupancyMap& map, const CellIndex& cell) {
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (map.ClassOf({cell.x + dx, cell.y + dy}) == CellClass::kOccupied) return true;
    }
  }
  return false;
}

// Of the cells free in `reference`, the share also free in `map`.
double FreeAgreement(const OccupancyMap& reference, const OccupancyMap& map) {
  int free = 0, agree = 0;
  const CellBox& box = reference.box();
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    if (!reference.IsFree(cell)) continue;
    ++free;
    if (map.IsFree(cell)) ++agree;
  }
  REQUIRE(free > 0);
  return static_cast<double>(agree) / free;
}

TEST_CASE("map merge: with the exact transform A knows every free cell either robot saw") {
  const GroundTruthMap world = TwoRoomFloor();
  const OccupancyMap b = ExploreRightRoom(world);
  OccupancyMap a = ExploreLeftRoom(world);
  const OccupancyMap a_before = a;
  a.MergeFrom(b, kBInA);

  int checked = 0, missing = 0, gained = 0;
  const GridLimits& limits = world.limits();
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    const CellIndex world_cell = limits.Unflat(flat);
    if (!world.IsFree(world_cell)) continue;
    const Point2 centre = limits.CenterOf(world_cell);
    const CellIndex in_a = CellUnder(a, kFrameA, centre);
    const bool seen_by_a = a_before.IsKnown(in_a);
    // A's cell samples B within half a cell diagonal of this centre, so it
    // may land on a neighbour of B's cell: count cells B knows all around.
    const bool seen_by_b = KnownWithNeighbours(b, CellUnder(b, FrameB(), centre));
    if (!seen_by_a && !seen_by_b) continue;
    ++checked;
    if (!a.IsKnown(in_a)) ++missing;
    if (!seen_by_a) ++gained;
  }
  CHECK(missing == 0);
  // B's room is mostly new to A: the merge must have brought in a lot.
  CHECK(gained > 2000);
  CHECK(checked > gained);
}

TEST_CASE("map merge: walls only B saw are occupied in A's map") {
  const GroundTruthMap world = TwoRoomFloor();
  const OccupancyMap b = ExploreRightRoom(world);
  OccupancyMap a = ExploreLeftRoom(world);
  const OccupancyMap a_before = a;
  a.MergeFrom(b, kBInA);

  const auto occupied_in_b = [&b](const CellIndex& cell) {
    return b.ClassOf(cell) == CellClass::kOccupied;
  };
  int walls = 0, lost_from_runs = 0, lost_lone = 0;
  const GridLimits& limits = world.limits();
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    const CellIndex world_cell = limits.Unflat(flat);
    if (world.cells.at(world_cell) != TerrainCell::kOccupied) continue;
    const Point2 centre = limits.CenterOf(world_cell);
    const CellIndex in_b = CellUnder(b, FrameB(), centre);
    if (!occupied_in_b(in_b)) continue;
    const CellIndex in_a = CellUnder(a, kFrameA, centre);
    if (a_before.IsKnown(in_a)) continue;
    ++walls;
    // Nearest-neighbour resampling may shift a rotated wall by one cell.
    if (OccupiedNear(a, in_a)) continue;
    const bool in_run = occupied_in_b({in_b.x + 1, in_b.y}) ||
                        occupied_in_b({in_b.x - 1, in_b.y}) ||
                        occupied_in_b({in_b.x, in_b.y + 1}) || occupied_in_b({in_b.x, in_b.y - 1});
    ++(in_run ? lost_from_runs : lost_lone);
  }
  CHECK(walls > 300);
  // A wall face (a 4-connected run) comes through whole; a hit touching the
  // rest only diagonally may fall between the rotated samples (documented).
  CHECK(lost_from_runs == 0);
  CHECK(lost_lone * 100 <= walls);
}

// Every cell of `merged` (`before` merged with `other` under other_in_this)
// holds what sampling `other` at the cell's centre gives: the clamped sum of
// both log-odds where other knows the cell, else `before`'s value. Cells a few
// beyond merged's storage are checked too, so evidence left out of its growth
// counts. Returns the mismatches; counts in `summed` the cells both maps knew.
int MergeMismatches(const OccupancyMap& before, const OccupancyMap& other, const Pose2& other_in_this,
                    const OccupancyMap& merged, int* summed) {
  const OccupancyMapOptions& options = merged.options();
  const Pose2 this_to_other = other_in_this.inverse();
  int mismatches = 0;
  constexpr int kBeyond = 5;
  const CellBox box{{merged.box().min.x - kBeyond, merged.box().min.y - kBeyond},
                    merged.box().width + 2 * kBeyond, merged.box().height + 2 * kBeyond};
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    const CellIndex source = other.CellOf(this_to_other * merged.CenterOf(cell));
    float expected = before.LogOddsOf(cell);
    if (other.IsKnown(source)) {
      expected = std::clamp(expected + other.LogOddsOf(source), options.log_odds_min, options.log_odds_max);
      if (before.IsKnown(cell)) ++*summed;
    }
    const CellClass expected_class = !before.IsKnown(cell) && !other.IsKnown(source) ? CellClass::kUnknown
                                     : expected > 0.0f                               ? CellClass::kOccupied
                                                                                     : CellClass::kFree;
    if (merged.LogOddsOf(cell) != expected || merged.ClassOf(cell) != expected_class) ++mismatches;
  }
  return mismatches;
}

TEST_CASE("map merge: every cell holds the clamped sum of both maps' log-odds") {
  const GroundTruthMap world = TwoRoomFloor();
  const OccupancyMap b = ExploreRightRoom(world);
  OccupancyMap a = ExploreLeftRoom(world);
  const OccupancyMap a_before = a;
  a.MergeFrom(b, kBInA);
  int summed = 0;
  CHECK(MergeMismatches(a_before, b, kBInA, a, &summed) == 0);
  // Both robots saw the door region: some cells really were summed.
  CHECK(summed > 100);
}

TEST_CASE("map merge: rows are sampled exactly under axis-aligned and near-axis-aligned turns") {
  // MergeFrom scans each row only where its samples can fall on other's known
  // cells; a turn whose sample steps have a zero (or nearly zero) component
  // must lose no cell at the edges of that run. (Shifts keep samples off
  // other's cell edges, where this test's arithmetic and MergeFrom's may
  // round to different cells.)
  const GroundTruthMap world = TwoRoomFloor();
  const OccupancyMap b = ExploreRightRoom(world);
  const OccupancyMap a_before = ExploreLeftRoom(world);
  for (const double theta : {0.0, M_PI / 2, M_PI, -M_PI / 2, 1e-13, M_PI / 2 + 1e-13, 0.6, -2.5}) {
    for (const Point2& shift : {Point2(3.0, -1.0), Point2(0.0249, 0.0502), Point2(-0.0125, 2.0)}) {
      CAPTURE(theta);
      CAPTURE(shift.transpose());
      const Pose2 b_in_a{shift.x(), shift.y(), theta};
      OccupancyMap a = a_before;
      a.MergeFrom(b, b_in_a);
      int summed = 0;
      CHECK(MergeMismatches(a_before, b, b_in_a, a, &summed) == 0);
      CHECK(a.known_cell_count() >= b.known_cell_count() / 2);
    }
  }
}

TEST_CASE("map merge: the reported class changes are exactly the cells that changed, once each") {
  const GroundTruthMap world = TwoRoomFloor();
  const OccupancyMap b = ExploreRightRoom(world);
  OccupancyMap a = ExploreLeftRoom(world);
  const OccupancyMap a_before = a;
  const std::vector<CellClassChange> changes = a.MergeFrom(b, kBInA);

  std::vector<CellClassChange> recount;
  int newly_known = 0;
  const CellBox& box = a.box();
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    const CellClass before = a_before.ClassOf(cell), after = a.ClassOf(cell);
    if (before == after) continue;
    recount.push_back({cell, before, after});
    if (before == CellClass::kUnknown) ++newly_known;
  }
  REQUIRE(recount.size() > 1000u);
  REQUIRE(changes.size() == recount.size());
  // The recount runs row by row, the order the merge promises.
  int mismatches = 0;
  for (size_t i = 0; i < changes.size(); ++i) {
    if (changes[i].cell != recount[i].cell || changes[i].before != recount[i].before ||
        changes[i].after != recount[i].after) {
      ++mismatches;
    }
  }
  CHECK(mismatches == 0);
  CHECK(a.known_cell_count() == a_before.known_cell_count() + newly_known);
}

TEST_CASE("map merge: a slightly wrong transform still gives a mostly consistent map") {
  const GroundTruthMap world = TwoRoomFloor();
  const OccupancyMap b = ExploreRightRoom(world);
  const OccupancyMap a = ExploreLeftRoom(world);
  OccupancyMap exact = a, slightly_off = a, far_off = a;
  exact.MergeFrom(b, kBInA);
  slightly_off.MergeFrom(b, kBInA * Pose2{0.05, 0.0, 1.0 * kDegree});
  // A gross error, to show that the agreement measure does notice one.
  far_off.MergeFrom(b, kBInA * Pose2{0.5, -0.4, 10.0 * kDegree});
  CHECK(FreeAgreement(exact, slightly_off) > 0.95);
  CHECK(FreeAgreement(exact, far_off) < 0.9);
}

TEST_CASE("map merge: merging a map that knows nothing changes nothing") {
  const GroundTruthMap world = TwoRoomFloor();
  OccupancyMap a = ExploreLeftRoom(world);
  const OccupancyMap a_before = a;
  CHECK(a.MergeFrom(OccupancyMap(OccupancyMapOptions{}), kBInA).empty());
  CHECK(a.box() == a_before.box());
  CHECK(a.known_cell_count() == a_before.known_cell_count());
  int differing = 0;
  for (int flat = 0; flat < a.box().CellCount(); ++flat) {
    const CellIndex cell = a.box().Unflat(flat);
    if (a.ClassOf(cell) != a_before.ClassOf(cell) ||
        a.LogOddsOf(cell) != a_before.LogOddsOf(cell)) {
      ++differing;
    }
  }
  CHECK(differing == 0);
}

TEST_CASE("map merge: an empty map merged with the identity becomes a copy of the other") {
  const GroundTruthMap world = TwoRoomFloor();
  const OccupancyMap b = ExploreRightRoom(world);
  OccupancyMap copy(OccupancyMapOptions{});
  const std::vector<CellClassChange> changes = copy.MergeFrom(b, Pose2{});
  CHECK(static_cast<int>(changes.size()) == b.known_cell_count());
  CHECK(copy.known_cell_count() == b.known_cell_count());
  int differing = 0;
  for (int flat = 0; flat < b.box().CellCount(); ++flat) {
    const CellIndex cell = b.box().Unflat(flat);
    if (copy.ClassOf(cell) != b.ClassOf(cell) || copy.LogOddsOf(cell) != b.LogOddsOf(cell)) {
      ++differing;
    }
  }
  CHECK(differing == 0);
}

TEST_CASE("map merge: merging the same evidence twice counts it twice but keeps every class") {
  const GroundTruthMap world = TwoRoomFloor();
  OccupancyMap a = ExploreLeftRoom(world);
  const OccupancyMap a_before = a;
  // Merging a map into itself must read a stable copy although the map grows.
  CHECK(a.MergeFrom(a, Pose2{}).empty());
  const OccupancyMapOptions& options = a.options();
  int differing = 0, strengthened = 0;
  for (int flat = 0; flat < a_before.box().CellCount(); ++flat) {
    const CellIndex cell = a_before.box().Unflat(flat);
    const float once = a_before.LogOddsOf(cell);
    if (a.LogOddsOf(cell) != std::clamp(2.0f * once, options.log_odds_min, options.log_odds_max) ||
        a.ClassOf(cell) != a_before.ClassOf(cell)) {
      ++differing;
    }
    if (std::abs(a.LogOddsOf(cell)) > std::abs(once)) ++strengthened;
  }
  CHECK(differing == 0);
  CHECK(strengthened > 0);
}

TEST_CASE("map merge: cells saturated free take every raising sample, the lone one and the inconsistent one too") {
  // MergeFrom skips saturated free cells whose samples fall in blocks of
  // other without a log-odds above 0: whatever lies in other, one raising
  // cell in a block of free ones, exactly-0 evidence, a cell whose class
  // says free but whose log-odds is above 0 (a teammate's map off the wire
  // may hold one), must come out as the clamped sum.
  const OccupancyMapOptions options;
  const CellBox box{{-30, -20}, 60, 50};
  const OccupancyMap a = OccupancyMap::FromCells(
      options, box, std::vector<float>(box.CellCount(), options.log_odds_min),
      std::vector<CellClass>(box.CellCount(), CellClass::kFree));
  std::vector<float> log_odds(box.CellCount(), -0.5f);
  std::vector<CellClass> classes(box.CellCount(), CellClass::kFree);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, box.CellCount() - 1);
  for (int i = 0; i < 12; ++i) {
    const int flat = pick(rng);
    log_odds[flat] = 0.9f;
    classes[flat] = CellClass::kOccupied;
  }
  for (int i = 0; i < 12; ++i) log_odds[pick(rng)] = 0.0f;
  for (int i = 0; i < 12; ++i) {
    const int flat = pick(rng);
    log_odds[flat] = 2.5f;  // Class free: inconsistent.
    classes[flat] = CellClass::kFree;
  }
  for (int i = 0; i < 200; ++i) classes[pick(rng)] = CellClass::kUnknown;
  const OccupancyMap b = OccupancyMap::FromCells(options, box, log_odds, classes);
  for (const Pose2& b_in_a : {Pose2{}, Pose2{0.0249, 0.0502, 0.3}, Pose2{-0.3, 0.2, -2.1}}) {
    CAPTURE(b_in_a.theta);
    OccupancyMap merged = a;
    merged.MergeFrom(b, b_in_a);
    int summed = 0;
    CHECK(MergeMismatches(a, b, b_in_a, merged, &summed) == 0);
    CHECK(summed > 1000);
  }
}

TEST_CASE("relative pose: the map frame transform is recovered exactly from true poses") {
  // Truth in a world frame: both map frames (start poses) and both bodies.
  const Pose2 a_map{1.0, 2.0, 0.3}, b_map{-4.0, 7.5, 2.9};
  const Pose2 a_body{3.0, 1.0, -2.5}, b_body{2.0, 3.0, 3.0};
  const Pose2 measured = a_body.inverse() * b_body;  // B as A's sensor sees it.
  const Pose2 recovered =
      MapFrameTransform(a_map.inverse() * a_body, measured, b_map.inverse() * b_body);
  const Pose2 truth = a_map.inverse() * b_map;
  CHECK(recovered.x == doctest::Approx(truth.x).epsilon(1e-12));
  CHECK(recovered.y == doctest::Approx(truth.y).epsilon(1e-12));
  CHECK(NormalizeAngle(recovered.theta - truth.theta) == doctest::Approx(0.0).epsilon(1e-12));
  // The transform takes a point of B's map to where A's map has the same world point.
  const Point2 in_b{1.5, -0.7};
  CHECK((a_map * (recovered * in_b) - b_map * in_b).norm() < 1e-12);
}

}  // namespace
}  // namespace rendezvous
