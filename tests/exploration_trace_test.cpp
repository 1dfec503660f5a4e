#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "agent/exploration_trace.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

// A 12 x 12 m room (free in [0.5, 11.5]) mapped from its centre: all known.
struct KnownRoom {
  GroundTruthMap world = testing::WorldFromText(
      {"########################", "#......................#", "#......................#",
       "#......................#", "#......................#", "#......................#",
       "#......................#", "#......................#", "#......................#",
       "#......................#", "#......................#", "#......................#",
       "#......................#", "#......................#", "#......................#",
       "#......................#", "#......................#", "#......................#",
       "#......................#", "#......................#", "#......................#",
       "#......................#", "#......................#", "########################"},
      0.5);
  OccupancyMap map{OccupancyMapOptions{}};
  KnownRoom() {
    std::mt19937_64 rng(1);
    LidarOptions lidar;
    lidar.range_noise_stddev_m = 0.0;
    lidar.beam_count = 2880;
    for (const Point2& at : {Point2(6.0, 6.0), Point2(3.0, 3.0), Point2(9.0, 9.0), Point2(3.0, 9.0), Point2(9.0, 3.0)}) {
      map.IntegrateScan({at.x(), at.y(), 0.0}, SimulateScan(world, {at.x(), at.y(), 0.0}, lidar, rng));
    }
  }
};

ExplorationTraceOptions FastDecay(int poses_per_frontier) {
  ExplorationTraceOptions options;
  options.decay_time_s = 10.0;
  options.poses_per_virtual_frontier = poses_per_frontier;
  return options;
}

double DistanceToNearest(const Point2& point, const std::vector<Point2>& centres) {
  double best = 1e9;
  for (const Point2& centre : centres) best = std::min(best, (point - centre).norm());
  return best;
}

TEST_CASE("exploration trace: poses are recorded once per period and cover a disc of the footprint radius") {
  const KnownRoom room;
  ExplorationTrace trace(0.05, ExplorationTraceOptions{});
  trace.Update(0.0, {4.0, 4.0}, room.map);
  trace.Update(1.0, {4.5, 4.0}, room.map);  // Within the period: not recorded.
  trace.Update(2.0, {5.0, 4.0}, room.map);
  REQUIRE(trace.remembered_poses().size() == 2u);
  CHECK(trace.Covers(Point2(4.0, 5.4)));
  CHECK_FALSE(trace.Covers(Point2(4.0, 5.6)));
  CHECK(trace.Covers(Point2(6.4, 4.0)));
  CHECK_FALSE(trace.Covers(Point2(2.4, 4.0)));
  CHECK(trace.virtual_frontiers().empty());
}

TEST_CASE("exploration trace: one forgotten pose leaves the crescent's contour as one virtual frontier") {
  const KnownRoom room;
  ExplorationTrace trace(0.05, FastDecay(1));
  const Point2 forgotten(5.0, 6.0), kept(7.0, 6.0);
  trace.Update(0.0, forgotten, room.map);
  trace.Update(8.0, kept, room.map);
  CHECK(trace.virtual_frontiers().empty());  // Nothing older than 10 s yet.
  trace.Update(10.5, kept, room.map);         // The first pose is forgotten.
  REQUIRE(trace.remembered_poses().front().time_s == 8.0);
  REQUIRE(trace.virtual_frontiers().size() == 1u);
  const Frontier& frontier = trace.virtual_frontiers()[0];
  // Outer arc of the forgotten disc outside the kept one (263.6 deg of r = 1.5)
  // plus the kept disc's arc inside it (96.4 deg): 9.4 m, counted in cells.
  CHECK(frontier.length_m > 7.5);
  CHECK(frontier.length_m < 12.0);
  for (const CellIndex& cell : frontier.cells) {
    const Point2 centre((cell.x + 0.5) * 0.05, (cell.y + 0.5) * 0.05);
    const double to_forgotten = (centre - forgotten).norm(), to_kept = (centre - kept).norm();
    // Discs are centred on the pose's cell: allow a cell's half-diagonal.
    CHECK(to_forgotten <= 1.5 + 0.04);  // Inside the forgotten disc...
    CHECK(to_kept > 1.5 - 0.04);        // ...outside the remembered one...
    // ...on one of the two circles.
    CHECK(std::min(std::abs(to_forgotten - 1.5), std::abs(to_kept - 1.5)) < 0.1);
  }
  CHECK(frontier.centroid.x() < forgotten.x());  // The long arc lies away from the kept pose.
}

TEST_CASE("exploration trace: the authors' geometry keeps only the kept disc's arc inside the forgotten one") {
  const KnownRoom room;
  ExplorationTraceOptions options = FastDecay(1);
  options.geometry = VirtualFrontierGeometry::kAuthors;
  ExplorationTrace trace(0.05, options);
  const Point2 forgotten(5.0, 6.0), kept(7.0, 6.0);
  trace.Update(0.0, forgotten, room.map);
  trace.Update(8.0, kept, room.map);
  trace.Update(10.5, kept, room.map);
  REQUIRE(trace.virtual_frontiers().size() == 1u);
  const Frontier& frontier = trace.virtual_frontiers()[0];
  // The kept disc's arc inside the forgotten one: 96.4 deg of r = 1.5, 2.5 m
  // (4-connected cells count up to about 1.4x that).
  CHECK(frontier.length_m > 2.0);
  CHECK(frontier.length_m < 4.0);
  for (const CellIndex& cell : frontier.cells) {
    const Point2 centre((cell.x + 0.5) * 0.05, (cell.y + 0.5) * 0.05);
    CHECK((centre - forgotten).norm() <= 1.5 + 0.04);
    CHECK(std::abs((centre - kept).norm() - 1.5) < 0.1);  // Just outside the kept disc.
    CHECK_FALSE(trace.Covers(cell));
  }
  // The arc runs from x = 5.5 (the kept circle's leftmost point) to the
  // circles' crossing at x = 6.
  CHECK(frontier.centroid.x() > 5.5);
  CHECK(frontier.centroid.x() < 6.0);
}

TEST_CASE("exploration trace: with the authors' geometry only every n-th forgotten disc makes a frontier") {
  const KnownRoom room;
  ExplorationTraceOptions options = FastDecay(3);
  options.geometry = VirtualFrontierGeometry::kAuthors;
  ExplorationTrace trace(0.05, options);
  // A walk along x, poses 1 m apart: of the three forgotten discs only the
  // third (x = 4.5) counts, and in it the edge of the oldest kept disc (x = 5.5).
  for (int step = 0; step <= 6; ++step) trace.Update(2.0 * step, {2.5 + step, 6.0}, room.map);
  trace.Update(14.5, {8.5, 6.0}, room.map);  // Poses at t = 0, 2, 4 forgotten.
  REQUIRE(trace.virtual_frontiers().size() == 1u);
  for (const CellIndex& cell : trace.virtual_frontiers()[0].cells) {
    const Point2 centre((cell.x + 0.5) * 0.05, (cell.y + 0.5) * 0.05);
    CHECK((centre - Point2(4.5, 6.0)).norm() <= 1.5 + 0.04);  // The third disc only.
    CHECK(std::abs((centre - Point2(5.5, 6.0)).norm() - 1.5) < 0.1);  // The oldest kept disc's edge.
  }
}

TEST_CASE("exploration trace: virtual frontiers appear only once a batch of poses is forgotten") {
  const KnownRoom room;
  ExplorationTrace trace(0.05, FastDecay(3));
  // A walk along x; poses every 2 s, 1 m apart.
  for (int step = 0; step <= 5; ++step) trace.Update(2.0 * step, {2.5 + step, 6.0}, room.map);
  trace.Update(12.5, {8.0, 6.0}, room.map);  // Poses at t = 0, 2 forgotten: a batch of 3 is not full.
  CHECK(trace.virtual_frontiers().empty());
  trace.Update(14.5, {8.0, 6.0}, room.map);  // The third is forgotten.
  CHECK_FALSE(trace.virtual_frontiers().empty());
}

TEST_CASE("exploration trace: the trace clips virtual frontiers when the robot comes back") {
  const KnownRoom room;
  ExplorationTrace trace(0.05, FastDecay(1));
  trace.Update(0.0, {4.0, 6.0}, room.map);
  trace.Update(10.5, {8.0, 6.0}, room.map);
  REQUIRE(trace.virtual_frontiers().size() == 1u);  // The whole circle around (4, 6).
  const double full_length = trace.virtual_frontiers()[0].length_m;
  // Back near the forgotten place: the new disc removes part of the circle.
  trace.Update(12.5, {5.5, 6.0}, room.map);
  double clipped_length = 0.0;
  for (const Frontier& frontier : trace.virtual_frontiers()) {
    clipped_length += frontier.length_m;
    for (const CellIndex& cell : frontier.cells) CHECK_FALSE(trace.Covers(cell));
  }
  CHECK(clipped_length < full_length - 1.0);
  CHECK(clipped_length > 0.0);
  // Standing on it: what is left is shorter than the minimum and dropped.
  trace.Update(14.5, {4.0, 6.0}, room.map);
  CHECK(trace.virtual_frontiers().empty());
}

TEST_CASE("exploration trace: a new pose clips only the virtual frontiers under its disc, in place") {
  const KnownRoom room;
  ExplorationTrace trace(0.05, FastDecay(1));
  trace.Update(0.0, {3.0, 6.0}, room.map);
  trace.Update(2.0, {9.0, 6.0}, room.map);
  trace.Update(10.5, {6.0, 10.0}, room.map);  // Forgets (3, 6): circle A.
  trace.Update(12.5, {6.0, 10.0}, room.map);  // Forgets (9, 6): circle B.
  REQUIRE(trace.virtual_frontiers().size() == 2u);
  const std::vector<CellIndex> circle_a = trace.virtual_frontiers()[0].cells;
  const double length_b = trace.virtual_frontiers()[1].length_m;
  REQUIRE(trace.virtual_frontiers()[0].centroid.x() < 4.0);
  // Beside B: part of B goes, A (4.5 m from this disc) stays as it was, first.
  trace.Update(14.5, {7.8, 6.0}, room.map);
  REQUIRE(trace.virtual_frontiers().size() >= 2u);
  CHECK(trace.virtual_frontiers()[0].cells == circle_a);
  double clipped_b = 0.0;
  for (size_t i = 1; i < trace.virtual_frontiers().size(); ++i) {
    const Frontier& piece = trace.virtual_frontiers()[i];
    CHECK(piece.centroid.x() > 7.0);
    clipped_b += piece.length_m;
    for (const CellIndex& cell : piece.cells) CHECK_FALSE(trace.Covers(cell));
  }
  CHECK(clipped_b < length_b - 1.0);
  CHECK(clipped_b > 0.0);

  // Merged into a trace with no pose from a teammate whose pose covers part
  // of it, A is clipped at once.
  ExplorationTrace received(0.05, FastDecay(1));
  received.MergeFrom(SharedTrace{{{20.0, {3.8, 6.0}}}, {trace.virtual_frontiers()[0]}}, Pose2{});
  REQUIRE_FALSE(received.virtual_frontiers().empty());
  size_t kept = 0;
  for (const Frontier& piece : received.virtual_frontiers()) {
    kept += piece.cells.size();
    for (const CellIndex& cell : piece.cells) CHECK_FALSE(received.Covers(cell));
  }
  CHECK(kept < circle_a.size());
}

TEST_CASE("exploration trace: a trace of poses only forgets and covers as usual but makes and takes no virtual frontiers") {
  const KnownRoom room;
  ExplorationTraceOptions poses_only = FastDecay(1);
  poses_only.make_virtual_frontiers = false;
  ExplorationTrace full(0.05, FastDecay(1)), bare(0.05, poses_only);
  for (ExplorationTrace* trace : {&full, &bare}) {
    trace->Update(0.0, {4.0, 6.0}, room.map);
    trace->Update(10.5, {8.0, 6.0}, room.map);
  }
  REQUIRE(full.virtual_frontiers().size() == 1u);
  CHECK(bare.virtual_frontiers().empty());
  REQUIRE(bare.remembered_poses().size() == 1u);
  CHECK(bare.Covers(Point2(8.0, 7.4)));
  CHECK_FALSE(bare.Covers(Point2(4.0, 6.0)));  // Forgotten.
  bare.MergeFrom(full.Shared(), Pose2{});
  CHECK(bare.virtual_frontiers().empty());
  CHECK(bare.remembered_poses().size() == 1u);  // The same pose, held once.
}

TEST_CASE("exploration trace: virtual frontiers lie in known free space only") {
  KnownRoom room;
  ExplorationTrace trace(0.05, FastDecay(1));
  // Next to the wall at x = 0.5: the disc's left part is wall or beyond.
  trace.Update(0.0, {1.0, 6.0}, room.map);
  trace.Update(10.5, {9.0, 6.0}, room.map);
  REQUIRE_FALSE(trace.virtual_frontiers().empty());
  for (const Frontier& frontier : trace.virtual_frontiers()) {
    for (const CellIndex& cell : frontier.cells) {
      CHECK(room.map.IsFree(cell));
      CHECK((cell.x + 0.5) * 0.05 > 0.5);
    }
  }
  CHECK(DistanceToNearest(trace.virtual_frontiers()[0].centroid, {{1.0, 6.0}}) < 1.5);
}

TEST_CASE("exploration trace: merging a teammate's trace again does not duplicate its virtual frontiers") {
  const KnownRoom room;
  ExplorationTrace mine(0.05, FastDecay(1)), teammate(0.05, FastDecay(1));
  teammate.Update(0.0, {4.0, 6.0}, room.map);
  teammate.Update(10.5, {9.0, 9.0}, room.map);
  REQUIRE(teammate.virtual_frontiers().size() == 1u);
  const auto cell_count = [](const ExplorationTrace& trace) {
    size_t cells = 0;
    for (const Frontier& frontier : trace.virtual_frontiers()) cells += frontier.cells.size();
    return cells;
  };
  mine.Update(10.5, {9.0, 3.0}, room.map);
  mine.MergeFrom(teammate.Shared(), Pose2{});
  const size_t after_first = cell_count(mine);
  CHECK(after_first > 0u);
  mine.MergeFrom(teammate.Shared(), Pose2{});
  CHECK(cell_count(mine) == after_first);
  // Again through slightly different frames (another measurement, another chain).
  for (int meeting = 0; meeting < 5; ++meeting) {
    mine.MergeFrom(teammate.Shared(), Pose2{0.04 * (meeting % 2), -0.03, 0.002 * meeting});
    CHECK(cell_count(mine) <= after_first + after_first / 10);
  }
  // And the teammate's remembered poses now clip this robot's frontiers too.
  CHECK(mine.Covers(Point2(9.0, 9.0)));
}

TEST_CASE("exploration trace: merging keeps touching virtual frontiers apart instead of fusing them") {
  // Two consecutive forgotten poses 2.5 m apart leave two contours that touch
  // along an arc (the first one's inner arc against the second disc, and the
  // second one's circle), as consecutive batches do along a corridor. They
  // are two virtual frontiers, and must stay two when traces are merged:
  // regrouping all cells into connected pieces fused such ladders into one
  // frontier hundreds of metres "long" that outranked everything else.
  const KnownRoom room;
  ExplorationTrace mine(0.05, FastDecay(1));
  mine.Update(0.0, {4.0, 6.0}, room.map);
  mine.Update(2.0, {6.5, 6.0}, room.map);
  mine.Update(10.5, {9.5, 10.0}, room.map);  // (4, 6) is forgotten.
  mine.Update(12.5, {9.5, 10.0}, room.map);  // (6.5, 6) is forgotten.
  REQUIRE(mine.virtual_frontiers().size() == 2u);
  const auto touching = [](const Frontier& a, const Frontier& b) {
    for (const CellIndex& p : a.cells) {
      for (const CellIndex& q : b.cells) {
        if (std::abs(p.x - q.x) <= 1 && std::abs(p.y - q.y) <= 1) return true;
      }
    }
    return false;
  };
  REQUIRE(touching(mine.virtual_frontiers()[0], mine.virtual_frontiers()[1]));
  const auto lengths = [](const ExplorationTrace& trace) {
    std::vector<double> result;
    for (const Frontier& frontier : trace.virtual_frontiers()) result.push_back(frontier.length_m);
    std::sort(result.begin(), result.end());
    return result;
  };
  const std::vector<double> before = lengths(mine);
  CHECK(before.back() < 12.0);  // Each about one circle of r = 1.5.

  // A teammate that has none of its own: this robot's frontiers are unchanged.
  ExplorationTrace teammate(0.05, FastDecay(1));
  mine.MergeFrom(teammate.Shared(), Pose2{});
  CHECK(lengths(mine) == before);
  // The other way round: the teammate takes them as two frontiers too.
  teammate.MergeFrom(mine.Shared(), Pose2{});
  CHECK(lengths(teammate) == before);
}

TEST_CASE("exploration trace: robots that meet again do not multiply each other's poses") {
  const KnownRoom room;
  ExplorationTrace a(0.05, ExplorationTraceOptions{}), b(0.05, ExplorationTraceOptions{});
  for (double time_s = 0.0; time_s < 20.0; time_s += 2.0) {
    a.Update(time_s, {3.0 + 0.2 * time_s, 3.0}, room.map);
    b.Update(time_s, {3.0 + 0.2 * time_s, 9.0}, room.map);
  }
  REQUIRE(a.remembered_poses().size() == 10u);
  // b's frame is a's shifted by 1 cm (a slightly different measurement each time).
  const Pose2 b_in_a{0.01, 0.0, 0.0};
  a.MergeFrom(b.Shared(), b_in_a);
  b.MergeFrom(a.Shared(), b_in_a.inverse());
  CHECK(a.remembered_poses().size() == 20u);
  CHECK(b.remembered_poses().size() == 20u);
  // Meeting again, and again through a third chain of frames: nothing new.
  for (int meeting = 0; meeting < 5; ++meeting) {
    a.MergeFrom(b.Shared(), Pose2{0.02, -0.01, 0.001});
    b.MergeFrom(a.Shared(), Pose2{-0.02, 0.01, -0.001});
  }
  CHECK(a.remembered_poses().size() == 20u);
  CHECK(b.remembered_poses().size() == 20u);
  // Forgetting still clears the whole trace: the disc counts stayed balanced.
  a.Update(1000.0, {6.0, 6.0}, room.map);
  CHECK(a.remembered_poses().size() == 1u);
  CHECK_FALSE(a.Covers(Point2(3.0, 3.0)));
  CHECK_FALSE(a.Covers(Point2(3.0, 9.0)));
}

}  // namespace
}  // namespace rendezvous
