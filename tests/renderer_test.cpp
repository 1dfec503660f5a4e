// Tests for the offscreen OpenGL renderer: backend names, contexts that
// render repeatedly and side by side, the canvas's shapes at the pixels its
// view maps them to, the trajectory report (paths, starts, joins, a
// follower's path ending at its join, legend, size), the line plot (a mean
// marker at its pixel, NaN and empty series), NiceTicks, atomic PNG writing
// on bad paths, and EGL where this machine has it. All check pixels.
#include <doctest/doctest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "tests/skip.h"
#include "tests/temp_dir.h"
#include "tests/test_worlds.h"
#include "visualizer/canvas.h"
#include "visualizer/gl_context.h"
#include "visualizer/line_plot.h"
#include "visualizer/trajectory_report.h"

namespace rendezvous {
namespace {

using testing::TempDir;

const Colour kWhite{255, 255, 255};

cv::Vec3b PixelAt(const cv::Mat& image, const cv::Point2d& pixel) {
  REQUIRE(pixel.x >= 0.0);
  REQUIRE(pixel.y >= 0.0);
  REQUIRE(pixel.x < image.cols);
  REQUIRE(pixel.y < image.rows);
  return image.at<cv::Vec3b>(static_cast<int>(pixel.y), static_cast<int>(pixel.x));
}

bool Near(const cv::Vec3b& bgr, const Colour& colour, int tolerance = 24) {
  return std::abs(bgr[2] - colour.r) <= tolerance && std::abs(bgr[1] - colour.g) <= tolerance &&
         std::abs(bgr[0] - colour.b) <= tolerance;
}

bool NearAt(const cv::Mat& image, const cv::Point2d& pixel, const Colour& colour) {
  return Near(PixelAt(image, pixel), colour);
}

// Whether any pixel within `radius` of `pixel` has roughly `colour`.
bool AnyNear(const cv::Mat& image, const cv::Point2d& pixel, int radius, const Colour& colour) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      if (NearAt(image, pixel + cv::Point2d(dx, dy), colour)) return true;
    }
  }
  return false;
}

// Two robots crossing a 5 x 5 m room along y = 2 and y = 4, from x = 1 to 5
// in 100 s; robot 1 joins robot 0's cluster at 50 s (at x = 3).
RunOutcome TwoRobotsJoiningAtHalfTime() {
  RunOutcome outcome;
  for (int id = 0; id < 2; ++id) {
    RobotOutcome robot;
    robot.id = id;
    robot.start = {1.0, 2.0 + 2.0 * id, 0.0};
    for (int second = 0; second <= 100; ++second) {
      robot.trajectory.push_back(
          {static_cast<double>(second), {1.0 + 0.04 * second, robot.start.y, 0.0}});
    }
    outcome.robots.push_back(robot);
  }
  outcome.cluster_events = {{50.0, ClusterEventKind::kMerge, {{0, 1}}}};
  outcome.end_reason = EndReason::kRendezvous;
  outcome.rendezvous_time_s = 50.0;
  return outcome;
}

TEST_CASE("render backend: names parse and print, and anything else is an InputError naming it") {
  for (const RenderBackend backend :
       {RenderBackend::kAuto, RenderBackend::kOsMesa, RenderBackend::kEgl}) {
    CHECK(RenderBackendFromName(RenderBackendName(backend)) == backend);
  }
  CHECK(RenderBackendName(RenderBackend::kOsMesa) == "osmesa");
  CHECK_THROWS_WITH_AS(RenderBackendFromName("OSMesa"),
                       "render backend 'OSMesa': expected auto, osmesa or egl", InputError);
  CHECK_THROWS_WITH_AS(RenderBackendFromName(""), "render backend '': expected auto, osmesa or egl",
                       InputError);
}

TEST_CASE("gl context: OSMesa renders repeatedly in one process, auto picks it") {
  for (int round = 0; round < 8; ++round) {
    const Colour colour{static_cast<std::uint8_t>(30 * round), 200, 90};
    Canvas canvas(RenderBackend::kAuto, {40 + 10 * round, 30}, colour);
    CHECK(canvas.backend() == RenderBackend::kOsMesa);
    const cv::Mat image = canvas.Finish();
    REQUIRE(image.type() == CV_8UC3);
    CHECK(image.cols == 40 + 10 * round);
    CHECK(image.rows == 30);
    CHECK(Near(image.at<cv::Vec3b>(29, 39), colour, 0));
  }
  CHECK_THROWS_WITH_AS(GlContext(RenderBackend::kOsMesa, 0, 10),
                       "OpenGL: framebuffer size 0x10 is not positive", InputError);
  // Beyond the GL limit (16384 on llvmpipe); auto tries both backends and names both.
  CHECK_THROWS_WITH_AS(GlContext(RenderBackend::kOsMesa, 40000, 10),
                       doctest::Contains("OSMesa: cannot make a 40000x10 framebuffer"), InputError);
  CHECK_THROWS_WITH_AS(GlContext(RenderBackend::kAuto, 40000, 10),
                       doctest::Contains("no OpenGL backend: OSMesa: cannot make a 40000x10 "
                                         "framebuffer (status 0x"),
                       InputError);
}

TEST_CASE("canvas: two contexts alive at once keep their own pictures") {
  Canvas first(RenderBackend::kOsMesa, {64, 48}, kWhite);
  Canvas second(RenderBackend::kOsMesa, {64, 48}, kWhite);
  first.FillRect({{0.0, 0.0}, {32.0, 48.0}}, {255, 0, 0});    // Left half red...
  second.FillRect({{32.0, 0.0}, {64.0, 48.0}}, {0, 0, 255});  // ...right half blue.
  first.FillCircle({48.0, 24.0}, 6.0, {0, 160, 0});
  const cv::Mat one = first.Finish(), two = second.Finish();
  CHECK(Near(one.at<cv::Vec3b>(24, 10), {255, 0, 0}, 0));
  CHECK(Near(one.at<cv::Vec3b>(24, 48), {0, 160, 0}, 0));
  CHECK(Near(one.at<cv::Vec3b>(24, 60), kWhite, 0));
  CHECK(Near(two.at<cv::Vec3b>(24, 10), kWhite, 0));
  CHECK(Near(two.at<cv::Vec3b>(24, 48), {0, 0, 255}, 0));
}

TEST_CASE("canvas: shapes land where the view maps them, image texels stay sharp") {
  for (const bool supersample : {false, true}) {
    CAPTURE(supersample);
    Canvas canvas(RenderBackend::kOsMesa, {200, 100}, kWhite, supersample);
    // World [0, 10] x [0, 5] m fills the image, 20 px per metre, y up.
    const View view(WorldRect{{0.0, 0.0}, {10.0, 5.0}}, cv::Rect2d(0.0, 0.0, 200.0, 100.0));
    canvas.SetView(view);
    CHECK(view.PixelOf({0.0, 5.0}) == cv::Point2d(0.0, 0.0));
    CHECK(view.PixelOf({10.0, 0.0}) == cv::Point2d(200.0, 100.0));
    // A 2 x 2 image over [0, 2] x [3, 5]: row 0 (red, green) on top.
    cv::Mat texels(2, 2, CV_8UC3);
    texels.at<cv::Vec3b>(0, 0) = {0, 0, 255};
    texels.at<cv::Vec3b>(0, 1) = {0, 255, 0};
    texels.at<cv::Vec3b>(1, 0) = {255, 0, 0};
    texels.at<cv::Vec3b>(1, 1) = {0, 0, 0};
    canvas.DrawImage(texels, {{0.0, 3.0}, {2.0, 5.0}});
    canvas.DrawPolyline({{3.0, 1.0}, {9.0, 1.0}, {9.0, 4.0}}, 4.0, {200, 0, 200});
    canvas.StrokeCircle({5.0, 3.5}, 10.0, 3.0, {0, 120, 0});
    canvas.DrawCross({7.0, 3.5}, 8.0, 3.0, {0, 0, 200});
    canvas.FillRect({{3.0, 2.0}, {4.0, 3.0}}, {0, 0, 0, 128});
    canvas.DrawText({5.0, 0.25}, "text", 8.0, {0, 0, 0});  // At pixel (100, 95).
    const cv::Mat image = canvas.Finish();
    // Nearest-neighbour texels: each a sharp 20 x 20 square, right to its edge.
    CHECK(Near(PixelAt(image, {0.5, 0.5}), {255, 0, 0}, 0));
    CHECK(Near(PixelAt(image, {19.5, 19.5}), {255, 0, 0}, 0));
    CHECK(Near(PixelAt(image, {20.5, 19.5}), {0, 255, 0}, 0));
    CHECK(Near(PixelAt(image, {19.5, 20.5}), {0, 0, 255}, 0));
    CHECK(Near(PixelAt(image, {39.5, 39.5}), {0, 0, 0}, 0));
    CHECK(Near(PixelAt(image, {40.5, 39.5}), kWhite, 0));
    // The polyline along its segments and at its corner; not beyond its width.
    CHECK(NearAt(image, view.PixelOf({4.0, 1.0}), {200, 0, 200}));
    CHECK(NearAt(image, view.PixelOf({9.0, 1.0}), {200, 0, 200}));
    CHECK(NearAt(image, view.PixelOf({9.0, 3.0}), {200, 0, 200}));
    CHECK(NearAt(image, view.PixelOf({4.0, 1.0}) + cv::Point2d(0.0, 4.0), kWhite));
    // The ring on its rim, hollow inside.
    CHECK(NearAt(image, view.PixelOf({5.0, 3.5}) + cv::Point2d(10.0, 0.0), {0, 120, 0}));
    CHECK(NearAt(image, view.PixelOf({5.0, 3.5}) + cv::Point2d(0.0, -10.0), {0, 120, 0}));
    CHECK(NearAt(image, view.PixelOf({5.0, 3.5}), kWhite));
    // The cross at its centre and along its diagonals, not on its axes.
    CHECK(NearAt(image, view.PixelOf({7.0, 3.5}), {0, 0, 200}));
    CHECK(NearAt(image, view.PixelOf({7.0, 3.5}) + cv::Point2d(5.0, 5.0), {0, 0, 200}));
    CHECK(NearAt(image, view.PixelOf({7.0, 3.5}) + cv::Point2d(6.0, 0.0), kWhite));
    // Half-transparent black over white: mid grey.
    CHECK(NearAt(image, view.PixelOf({3.5, 2.5}), {127, 127, 127}));
    // The text, drawn after read-back, darkens some pixels near its anchor.
    bool text_drawn = false;
    for (int x = 100; x < 130; ++x) text_drawn |= image.at<cv::Vec3b>(95, x)[0] < 128;
    CHECK(text_drawn);
  }
}

TEST_CASE("reported paths: a follower's path stops at its join and resumes after a split") {
  RunOutcome outcome = TwoRobotsJoiningAtHalfTime();
  outcome.cluster_events.push_back({80.0, ClusterEventKind::kSplit, {{0}, {1}}});
  const std::vector<ReportedPath> paths = ReportedPaths(outcome);
  REQUIRE(paths.size() == 2);
  // The leader: one piece, the whole trajectory, no join.
  REQUIRE(paths[0].pieces.size() == 1);
  CHECK(paths[0].pieces[0].size() == 101);
  CHECK(paths[0].joins.empty());
  // The follower: up to its join at x = 3, then again from the split at x = 4.2.
  REQUIRE(paths[1].pieces.size() == 2);
  REQUIRE(paths[1].joins.size() == 1);
  CHECK(paths[1].joins[0].x() == doctest::Approx(3.0));
  CHECK(paths[1].joins[0].y() == doctest::Approx(4.0));
  CHECK(paths[1].pieces[0].front().x() == doctest::Approx(1.0));
  CHECK(paths[1].pieces[0].back().x() == doctest::Approx(3.0));
  CHECK(paths[1].pieces[1].front().x() == doctest::Approx(4.2));
  CHECK(paths[1].pieces[1].back().x() == doctest::Approx(5.0));
  // Joining between samples interpolates the join point.
  outcome.cluster_events = {{50.5, ClusterEventKind::kMerge, {{0, 1}}}};
  CHECK(ReportedPaths(outcome)[1].joins.at(0).x() == doctest::Approx(3.02));
}

TEST_CASE("trajectory report: paths, start circles, the join cross, legend and size") {
  const GroundTruthMap map = testing::ClosedRoom();
  TrajectoryReportOptions options;
  options.backend = RenderBackend::kOsMesa;
  options.width_px = 1200;
  options.seed = 3;
  const ReportImage report = RenderReport(map, {TwoRobotsJoiningAtHalfTime()}, {"FBR"}, options);
  const cv::Mat& image = report.image;
  REQUIRE(report.panels.size() == 1);
  const View& view = report.panels[0];
  CHECK(image.cols == 1200);
  // The 6 x 6 m map is square: its panel's height is its width, with room for
  // the title above and the legend below, inside the image.
  const cv::Point2d map_top_left = view.PixelOf({0.0, 6.0}),
                    map_bottom_right = view.PixelOf({6.0, 0.0});
  CHECK(map_bottom_right.x - map_top_left.x ==
        doctest::Approx(map_bottom_right.y - map_top_left.y));
  CHECK(map_top_left.y > 40.0);
  CHECK(image.rows - map_bottom_right.y > 20.0);
  CHECK(image.rows - map_bottom_right.y < 100.0);
  // The map: wall dark, free white.
  CHECK(NearAt(image, view.PixelOf({0.25, 3.0}), {60, 60, 60}));
  CHECK(NearAt(image, view.PixelOf({2.0, 3.0}), kWhite));
  const Colour leader = PaletteColour(0), follower = PaletteColour(1);
  // The leader's path all along; the follower's up to its join at x = 3, not after.
  for (const double x : {2.0, 3.0, 4.0, 4.9}) CHECK(NearAt(image, view.PixelOf({x, 2.0}), leader));
  CHECK(NearAt(image, view.PixelOf({2.0, 4.0}), follower));
  CHECK(NearAt(image, view.PixelOf({2.6, 4.0}), follower));
  for (const double x : {3.5, 4.0, 4.9})
    CHECK(!AnyNear(image, view.PixelOf({x, 4.0}), 3, follower));
  // The cross at the join: its centre and its arms off the path.
  const cv::Point2d join = view.PixelOf({3.0, 4.0});
  CHECK(NearAt(image, join, follower));
  CHECK(AnyNear(image, join + cv::Point2d(4.0, 4.0), 1, follower));
  CHECK(AnyNear(image, join + cv::Point2d(4.0, -4.0), 1, follower));
  // Start circles (radius 7.5 px at this width): the rim below the start, hollow between.
  for (int robot = 0; robot < 2; ++robot) {
    const cv::Point2d start = view.PixelOf({1.0, 2.0 + 2.0 * robot});
    CHECK(NearAt(image, start + cv::Point2d(0.0, 7.5), PaletteColour(robot)));
    CHECK(NearAt(image, start + cv::Point2d(0.0, -7.5), PaletteColour(robot)));
    CHECK(NearAt(image, start + cv::Point2d(0.0, 4.0), kWhite));
  }
  // The legend below the map shows both robots' colours; the title row has ink.
  const cv::Mat legend = image.rowRange(static_cast<int>(map_bottom_right.y) + 2, image.rows);
  int leader_pixels = 0, follower_pixels = 0, ink_pixels = 0;
  for (int y = 0; y < legend.rows; ++y) {
    for (int x = 0; x < legend.cols; ++x) {
      const cv::Vec3b pixel = legend.at<cv::Vec3b>(y, x);
      leader_pixels += Near(pixel, leader);
      follower_pixels += Near(pixel, follower);
      ink_pixels += pixel[0] < 100 && pixel[1] < 100 && pixel[2] < 100;
    }
  }
  CHECK(leader_pixels > 20);
  CHECK(follower_pixels > 20);
  CHECK(ink_pixels > 200);  // Text, symbols and the scale bar.
  CHECK(cv::countNonZero(image.rowRange(0, static_cast<int>(map_top_left.y)).reshape(1) < 100) >
        200);
}

TEST_CASE("trajectory report: layers tint what the explorer knew, its trace more, and dot its frontiers") {
  const GroundTruthMap map = testing::ClosedRoom();
  RunOutcome outcome = OutcomeAt(TwoRobotsJoiningAtHalfTime(), 40.0);
  LayerSnapshot layers;
  layers.time_s = 40.0;
  layers.cell_m = 0.05;
  layers.trace_radius_m = 0.5;
  ClusterLayer layer;
  layer.leader = 0;
  // Robot 0 knows the left half of the room (x < 3); its trace is one pose at
  // (1, 1); a real frontier runs up x = 3, a virtual one along y = 5.
  for (double x = 0.525; x < 3.0; x += 0.05) {
    for (double y = 0.525; y < 5.5; y += 0.05) layer.known_free_cells.push_back({x, y});
  }
  layer.trace_poses.push_back({1.0, 1.0});
  for (double y = 0.6; y < 1.6; y += 0.05) layer.frontier_cells.push_back({3.0, y});
  for (double x = 0.6; x < 1.6; x += 0.05) layer.virtual_frontier_cells.push_back({x, 5.0});
  layers.clusters.push_back(layer);
  outcome.layers = layers;
  TrajectoryReportOptions options;
  options.backend = RenderBackend::kOsMesa;
  options.width_px = 1200;
  const ReportImage report = RenderReport(map, {outcome}, {"FBR layers"}, options);
  const View& view = report.panels[0];
  const cv::Mat& image = report.image;
  const cv::Vec3b known = PixelAt(image, view.PixelOf({2.0, 0.8}));
  const cv::Vec3b traced = PixelAt(image, view.PixelOf({1.2, 1.0}));
  const cv::Vec3b unknown = PixelAt(image, view.PixelOf({4.5, 1.0}));
  CHECK(Near(unknown, kWhite, 4));  // Right half: nobody knew it; plain map.
  CHECK_FALSE(Near(known, kWhite, 10));
  const Colour leader = PaletteColour(0);
  // Tinted toward the leader's colour, the trace more than the rest.
  const auto distance = [&](const cv::Vec3b& pixel) {
    return std::abs(pixel[0] - leader.b) + std::abs(pixel[1] - leader.g) + std::abs(pixel[2] - leader.r);
  };
  CHECK(distance(traced) < distance(known));
  CHECK(distance(known) < distance(unknown));
  CHECK(NearAt(image, view.PixelOf({3.0, 1.0}), leader));
  CHECK(NearAt(image, view.PixelOf({1.0, 5.0}), {110, 30, 150}));
  // Without layers, the same place is plain free space.
  const ReportImage plain = RenderReport(map, {OutcomeAt(TwoRobotsJoiningAtHalfTime(), 40.0)}, {"FBR"}, options);
  CHECK(NearAt(plain.image, plain.panels[0].PixelOf({2.0, 0.8}), kWhite));
}

TEST_CASE("trajectory report: written as PNG, comparison panels side by side") {
  const TempDir directory;
  const GroundTruthMap map = testing::TwoClosedRooms();
  TrajectoryReportOptions options;
  options.backend = RenderBackend::kOsMesa;
  options.width_px = 640;
  options.method = "FBE";
  const RunOutcome outcome = TwoRobotsJoiningAtHalfTime();
  WriteTrajectoryReport(map, outcome, options, directory.File("report.png"));
  const cv::Mat written = cv::imread(directory.File("report.png"));
  CHECK(written.cols == 640);
  CHECK(written.rows == RenderReport(map, {outcome}, {"FBE"}, options).image.rows);
  CHECK(directory.Entries() == std::vector<std::string>{"report.png"});

  const ReportImage comparison = RenderReport(map, {outcome, outcome}, {"FBR", "FBE"}, options);
  REQUIRE(comparison.panels.size() == 2);
  CHECK(comparison.image.cols == 640);
  CHECK(comparison.image.rows < written.rows);  // Two half-width panels are lower.
  const double first_right = comparison.panels[0].PixelOf({11.5, 0.0}).x;
  const double second_left = comparison.panels[1].PixelOf({0.0, 0.0}).x;
  CHECK(second_left > first_right);
  for (const View& view : comparison.panels) {
    CHECK(NearAt(comparison.image, view.PixelOf({2.0, 2.0}), PaletteColour(0)));
  }
  WriteComparisonReport(map, {outcome, outcome}, {"FBR", "FBE"}, options,
                        directory.File("both.png"));
  CHECK(cv::imread(directory.File("both.png")).size() == comparison.image.size());
  CHECK_THROWS_WITH_AS(RenderReport(map, {outcome, outcome}, {"FBR"}, options),
                       "report: 2 runs but 1 labels", InputError);
  options.width_px = 100;
  CHECK_THROWS_WITH_AS(RenderReport(map, {outcome}, {""}, options),
                       "report width 100 px: expected 320 to 4096", InputError);
}

TEST_CASE("animation: the run as it stood at a time, and one PNG frame per period") {
  RunOutcome outcome = TwoRobotsJoiningAtHalfTime();
  outcome.sim_time_s = 100.0;
  const RunOutcome early = OutcomeAt(outcome, 30.0);
  CHECK(early.end_reason == EndReason::kRunning);
  CHECK_FALSE(early.rendezvous_time_s);
  CHECK(early.sim_time_s == 30.0);
  for (const RobotOutcome& robot : early.robots) {
    REQUIRE_FALSE(robot.trajectory.empty());
    CHECK(robot.trajectory.back().time_s == 30.0);
  }
  CHECK(early.cluster_events.empty());  // The join at 50 s has not happened yet.
  CHECK(OutcomeAt(outcome, 60.0).cluster_events.size() == 1u);
  CHECK(OutcomeAt(outcome, 100.0).end_reason == EndReason::kRendezvous);

  const TempDir directory;
  const GroundTruthMap map = testing::TwoClosedRooms();
  TrajectoryReportOptions options;
  options.backend = RenderBackend::kOsMesa;
  options.width_px = 320;
  CHECK(WriteTrajectoryFrames(map, outcome, options, 40.0, directory.File("")) == 3);  // 40 s, 80 s, the end.
  CHECK(directory.Entries() == std::vector<std::string>{"frame_0001.png", "frame_0002.png", "frame_0003.png"});
  // The first frame shows robot 0 only up to x = 2.6 (40 s).
  const ReportImage first = RenderReport(map, {OutcomeAt(outcome, 40.0)}, {""}, options);
  CHECK(cv::imread(directory.File("frame_0001.png")).size() == first.image.size());
  CHECK(AnyNear(first.image, first.panels[0].PixelOf({2.0, 2.0}), 2, PaletteColour(0)));
  CHECK_FALSE(AnyNear(first.image, first.panels[0].PixelOf({4.0, 2.0}), 2, PaletteColour(0)));
  CHECK_THROWS_AS(WriteTrajectoryFrames(map, outcome, options, 0.0, directory.File("")), InputError);
  CHECK_THROWS_AS(WriteTrajectoryFrames(map, outcome, options, 0.001, directory.File("")), InputError);
}

TEST_CASE("nice ticks: round steps of 1, 2 or 5 inside the range") {
  CHECK(NiceTicks(0.0, 100.0, 5) == std::vector<double>{0, 20, 40, 60, 80, 100});
  CHECK(NiceTicks(0.0, 10.0, 10) == std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  CHECK(NiceTicks(-3.0, 7.0, 4) == std::vector<double>{-2, 0, 2, 4, 6});
  CHECK(NiceTicks(812.0, 2950.0, 5) == std::vector<double>{1000, 1500, 2000, 2500});
  const std::vector<double> fine = NiceTicks(0.1, 0.35, 5);
  REQUIRE(fine.size() == 6);
  CHECK(fine.front() == doctest::Approx(0.1));
  CHECK(fine.back() == doctest::Approx(0.35));
  CHECK(NiceTicks(-1.0, 1.0, 2) == std::vector<double>{-1, 0, 1});  // A zero, not -0 or 1e-17.
  CHECK(NiceTicks(4.0, 4.0, 5) == std::vector<double>{4});
  CHECK(NiceTicks(5.0, 4.0, 5).empty());
  CHECK(NiceTicks(0.0, NAN, 5).empty());
  CHECK(NiceTicks(0.0, 1.0, 0) == std::vector<double>{0, 1});
}

TEST_CASE("line plot: an axis of counts gets whole-number ticks only") {
  LinePlot plot;
  plot.series = {{"FBR", {{1.0, 10.0, 1.0}, {2.0, 20.0, 2.0}, {3.0, 30.0, 3.0}}}};
  LinePlotOptions options;
  options.backend = RenderBackend::kOsMesa;
  const PlotImage fractional = RenderLinePlot(plot, options);
  CHECK(std::any_of(fractional.x_ticks.begin(), fractional.x_ticks.end(),
                    [](double tick) { return tick != std::round(tick); }));
  plot.whole_x = true;
  const PlotImage whole = RenderLinePlot(plot, options);
  CHECK(whole.x_ticks == std::vector<double>{1.0, 2.0, 3.0});
}

TEST_CASE("line plot: with a floor, neither the band nor the y axis goes below it") {
  LinePlot plot;
  plot.series = {{"FBR", {{1.0, 10.0, 30.0}, {2.0, 40.0, 30.0}}}};  // The band reaches -20.
  LinePlotOptions options;
  options.backend = RenderBackend::kOsMesa;
  const PlotImage unbounded = RenderLinePlot(plot, options);
  REQUIRE_FALSE(unbounded.y_ticks.empty());
  CHECK(unbounded.y_ticks.front() < 0.0);
  plot.y_min = 0.0;
  const PlotImage floored = RenderLinePlot(plot, options);
  REQUIRE_FALSE(floored.y_ticks.empty());
  CHECK(floored.y_ticks.front() == 0.0);
  // The band still fills down to the floor.
  const cv::Vec3b band = PixelAt(floored.image, floored.axes.PixelOf({1.3, 5.0}));
  CHECK(band[0] > band[2]);
}

// Finds the plot frame: the longest run of dark grey pixels along a row (the
// x axis) starting at the longest such run along a column (the y axis).
struct Frame {
  double left = 0, right = 0, top = 0, bottom = 0;
};
Frame FindFrame(const cv::Mat& image) {
  const auto ink = [&image](int x, int y) {
    const cv::Vec3b pixel = image.at<cv::Vec3b>(y, x);
    return pixel[0] < 170 && std::abs(pixel[0] - pixel[2]) < 12 &&
           std::abs(pixel[1] - pixel[2]) < 12;
  };
  Frame frame;
  int best = 0;
  for (int y = 0; y < image.rows; ++y) {
    int run = 0;
    for (int x = 0; x < image.cols; ++x) {
      run = ink(x, y) ? run + 1 : 0;
      if (run > best) {
        best = run;
        frame.bottom = y;
        frame.right = x;
      }
    }
  }
  best = 0;
  for (int x = 0; x < image.cols; ++x) {
    int run = 0;
    for (int y = 0; y < image.rows; ++y) {
      run = ink(x, y) ? run + 1 : 0;
      if (run > best) {
        best = run;
        frame.left = x;
        frame.top = y - run + 1;
      }
    }
  }
  return frame;
}

TEST_CASE("line plot: a mean marker at its pixel on a known axis range, NaN and empty series") {
  LinePlot plot{"Time to rendezvous", "robots", "time [s]", {}};
  // Means +- deviations span exactly [0, 100] in y and [0, 10] in x: round axis ends.
  plot.series.push_back({"FBR", {{10.0, 90.0, 10.0}, {0.0, 10.0, 10.0}, {5.0, 50.0, 5.0}}});
  plot.series.push_back(
      {"FBE", {{2.0, NAN, 1.0}, {NAN, 30.0, 1.0}, {4.0, 70.0, NAN}, {8.0, 75.0, 2.0}}});
  plot.series.push_back({"empty", {}});
  const PlotImage rendered = RenderLinePlot(plot, {RenderBackend::kOsMesa, 1000, 640});
  const cv::Mat& image = rendered.image;
  CHECK(image.cols == 1000);
  CHECK(image.rows == 640);
  const Frame frame = FindFrame(image);
  CHECK(frame.right - frame.left > 500);
  CHECK(frame.bottom - frame.top > 300);
  // Where (5, 50) must be on axes [0, 10] x [0, 100], from the frame alone.
  const cv::Point2d expected(0.5 * (frame.left + frame.right), 0.5 * (frame.top + frame.bottom));
  CHECK(NearAt(image, expected, PaletteColour(0)));
  // The marker, not just the line: a disc 5 px in radius, wider than the line (2.5 px).
  CHECK(NearAt(image, expected + cv::Point2d(0.0, 3.5), PaletteColour(0)));
  CHECK(NearAt(image, expected - cv::Point2d(0.0, 3.5), PaletteColour(0)));
  const cv::Point2d mapped = rendered.axes.PixelOf({5.0, 50.0});
  CHECK(std::abs(mapped.x - expected.x) < 2.0);
  CHECK(std::abs(mapped.y - expected.y) < 2.0);
  // The band: lighter than the line, tinted like it, beside the mean (50 +- 5 at x = 5).
  const cv::Vec3b band = PixelAt(image, rendered.axes.PixelOf({5.0, 53.5}));
  CHECK(band[0] > band[2]);  // Blue tint (series 0 is blue).
  CHECK(band[2] > 150);      // Light: translucent over white.
  // The second series: its drawable points have markers, the NaN ones nothing.
  CHECK(NearAt(image, rendered.axes.PixelOf({8.0, 75.0}), PaletteColour(1)));
  CHECK(NearAt(image, rendered.axes.PixelOf({4.0, 70.0}), PaletteColour(1)));
  CHECK(!AnyNear(image, rendered.axes.PixelOf({2.0, 30.0}), 3, PaletteColour(1)));

  const PlotImage empty = RenderLinePlot(LinePlot{"nothing", "x", "y", {{"none", {}}}}, {});
  CHECK(empty.image.size() == cv::Size(1000, 640));
  CHECK_THROWS_WITH_AS(RenderLinePlot(plot, {RenderBackend::kOsMesa, 200, 640}),
                       "plot size 200x640 px: expected 320-4096 x 240-4096", InputError);
}

TEST_CASE("png output: bad paths are one-line InputErrors and leave no file") {
  const TempDir directory;
  directory.Write("regular", "not a directory");
  const GroundTruthMap map = testing::ClosedRoom();
  TrajectoryReportOptions report_options;
  report_options.backend = RenderBackend::kOsMesa;
  report_options.width_px = 400;
  const LinePlot plot{"t", "x", "y", {{"a", {{0.0, 1.0, 0.5}, {1.0, 2.0, 0.5}}}}};
  const LinePlotOptions plot_options{RenderBackend::kOsMesa, 400, 300};
  for (const std::string& path :
       {directory.File("missing/report.png"), directory.File("regular/report.png"),
        directory.File("no_extension")}) {
    CAPTURE(path);
    CHECK_THROWS_WITH_AS(
        WriteTrajectoryReport(map, TwoRobotsJoiningAtHalfTime(), report_options, path),
        (path + ": cannot write file").c_str(), InputError);
    CHECK_THROWS_WITH_AS(WriteLinePlot(plot, plot_options, path),
                         (path + ": cannot write file").c_str(), InputError);
  }
  CHECK(directory.Entries() == std::vector<std::string>{"regular"});
}

TEST_CASE("egl: renders what OSMesa renders, alongside it, where this machine has EGL") {
  try {
    const GlContext probe(RenderBackend::kEgl, 8, 8);
    MESSAGE("EGL renderer: " << probe.renderer());
  } catch (const InputError& error) {
    testing::Skip("no EGL here: " + std::string(error.what()));
    return;
  }
  const GroundTruthMap map = testing::ClosedRoom();
  TrajectoryReportOptions options;
  options.width_px = 480;
  options.backend = RenderBackend::kEgl;
  const ReportImage egl = RenderReport(map, {TwoRobotsJoiningAtHalfTime()}, {"FBR"}, options);
  options.backend = RenderBackend::kOsMesa;
  const ReportImage osmesa = RenderReport(map, {TwoRobotsJoiningAtHalfTime()}, {"FBR"}, options);
  REQUIRE(egl.image.size() == osmesa.image.size());
  cv::Mat difference;
  cv::absdiff(egl.image, osmesa.image, difference);
  const cv::Scalar mean_difference = cv::mean(difference);
  for (int channel = 0; channel < 3; ++channel) {
    CHECK(mean_difference[channel] < 2.0);  // The same up to rasterization details.
  }
  CHECK(NearAt(egl.image, egl.panels[0].PixelOf({2.0, 2.0}), PaletteColour(0)));

  // Both backends alive at once, drawing in turns.
  Canvas on_egl(RenderBackend::kEgl, {32, 32}, kWhite);
  Canvas on_osmesa(RenderBackend::kOsMesa, {32, 32}, kWhite);
  for (int round = 0; round < 3; ++round) {
    on_egl.FillRect({{0.0, 0.0}, {16.0, 32.0}}, {200, 0, 0});
    on_osmesa.FillRect({{16.0, 0.0}, {32.0, 32.0}}, {0, 0, 200});
  }
  CHECK(on_egl.backend() == RenderBackend::kEgl);
  const cv::Mat red = on_egl.Finish(), blue = on_osmesa.Finish();
  CHECK(Near(red.at<cv::Vec3b>(16, 4), {200, 0, 0}, 0));
  CHECK(Near(red.at<cv::Vec3b>(16, 28), kWhite, 0));
  CHECK(Near(blue.at<cv::Vec3b>(16, 4), kWhite, 0));
  CHECK(Near(blue.at<cv::Vec3b>(16, 28), {0, 0, 200}, 0));
}

}  // namespace
}  // namespace rendezvous
