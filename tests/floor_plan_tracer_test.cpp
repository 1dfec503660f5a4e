#include "simulator/world/floor_plan_tracer.h"

#include <doctest/doctest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/input_error.h"

namespace rendezvous {
namespace {

// matplotlib's first three colours, as the authors' frames draw robots.
const Rgb kBlue{31, 119, 180}, kOrange{255, 127, 14}, kGreen{44, 160, 44};

cv::Scalar Bgr(const Rgb& rgb) { return cv::Scalar(rgb[2], rgb[1], rgb[0]); }

// A 300 x 200 px picture at 10 px/m, x = 0.1 u - 5, y = -0.1 v + 15: an
// outside frame around a 20 x 10 m hall (pixels 50..249 x 50..149) split at
// u = 150 by a 1-pixel wall with a 1 m door (v = 95..104), a diagonal
// 1-pixel wall in the left half, three markers and a small free island.
cv::Mat Picture() {
  cv::Mat picture(200, 300, CV_8UC3, Bgr({98, 114, 114}));
  cv::rectangle(picture, cv::Rect(50, 50, 200, 100), Bgr({189, 190, 186}), cv::FILLED);
  cv::line(picture, {150, 50}, {150, 94}, Bgr({0, 0, 0}), 1);
  cv::line(picture, {150, 105}, {150, 149}, Bgr({0, 0, 0}), 1);
  cv::line(picture, {60, 60}, {100, 100}, Bgr({0, 0, 0}), 1);
  cv::rectangle(picture, cv::Rect(10, 10, 3, 3), Bgr({189, 190, 186}), cv::FILLED);  // 0.09 m^2.
  for (const auto& [colour, centre] : {std::pair{kBlue, cv::Point(80, 130)}, std::pair{kOrange, cv::Point(200, 70)},
                                       std::pair{kGreen, cv::Point(230, 130)}}) {
    cv::circle(picture, centre, 5, Bgr(colour), cv::FILLED);
    cv::circle(picture, centre, 5, Bgr({0, 0, 0}), 1);
  }
  return picture;
}

Point2 World(double u, double v) { return {0.1 * u - 5.0, -0.1 * v + 15.0}; }

FloorPlanTraceOptions Options() {
  FloorPlanTraceOptions options;
  // Pixel centres: the blob centroid of a circle drawn at (u, v) is (u + 0.5, v + 0.5).
  options.markers = {{kBlue, World(80.5, 130.5)}, {kOrange, World(200.5, 70.5)}, {kGreen, World(230.5, 130.5)}};
  return options;
}

TEST_CASE("floor plan tracer: the markers fit scale and offset, and the hall comes out free behind walls") {
  const FloorPlanTrace trace = TraceFloorPlan(Picture(), Options());
  CHECK(trace.metres_per_pixel == doctest::Approx(0.1).epsilon(0.002));
  CHECK(trace.offset.x() == doctest::Approx(-5.0).epsilon(0.01));
  CHECK(trace.offset.y() == doctest::Approx(15.0).epsilon(0.01));
  REQUIRE(trace.rms_residual_m);
  CHECK(*trace.rms_residual_m < 0.02);
  REQUIRE(trace.markers.size() == 3);
  for (const TracedMarker& marker : trace.markers) {
    CHECK(trace.map.IsFree(marker.world));  // Painted over: the robot stands on free floor.
  }
  // The hall is 20 x 10 m; the thickening takes 0.05 m along half its 60 m
  // outline (it grows toward +x and -y), and walls 0.1-0.25 m along the 9 m
  // middle wall and the 5.7 m diagonal.
  CHECK(trace.free_area_m2 > 200.0 - 0.05 * 60 - 0.25 * 15);
  CHECK(trace.free_area_m2 < 200.0 - 0.02 * 60 - 0.1 * 15);
  // The free island is not part of the map; the door stays open.
  CHECK(trace.free_components_before == 1);
  CHECK(trace.free_components_after == 1);
  CHECK_FALSE(trace.map.IsFree(World(11.5, 11.5)));
  CHECK(trace.map.IsFree(World(150.5, 100.0)));
  // The map spans the hall plus the 1 m margin.
  CHECK(trace.map.limits().width * 0.05 == doctest::Approx(22.0).epsilon(0.01));
}

TEST_CASE("floor plan tracer: a one-pixel wall is at least two cells thick, diagonals leave no gap") {
  const FloorPlanTrace trace = TraceFloorPlan(Picture(), Options());
  const GridLimits& limits = trace.map.limits();
  // Across the middle wall at y = 5 m (v = 100 is the door; v = 120 is wall).
  const double y = World(0, 120).y();
  int occupied = 0;
  for (double x = World(140, 0).x(); x < World(160, 0).x(); x += 0.05) {
    occupied += trace.map.cells.at(limits.CellOf({x, y})) == TerrainCell::kOccupied;
  }
  CHECK(occupied >= 2);
  // Every cell on a line crossing the diagonal wall at right angles: free,
  // then walls, then free; no free cell between.
  const Point2 a = World(70, 90), b = World(90, 70);
  int changes = 0;
  bool was_free = true;
  for (double t = 0.0; t <= 1.0; t += 0.002) {
    const bool free = trace.map.IsFree(a + t * (b - a));
    changes += free != was_free;
    was_free = free;
  }
  CHECK(changes == 2);
  CHECK(trace.map.IsFree(a));
  CHECK(trace.map.IsFree(b));
}

TEST_CASE("floor plan tracer: a doorway's anti-aliased jambs are split, not taken for outside, and a doorway loses one cell") {
  // The middle wall's 1 m door (v = 95..104) gets jambs in two greys between
  // the wall and free colours, as a rasterised wall edge has them: the darker
  // one is wall, the lighter one free. Nearest-colour classing would take
  // both for the outside colour (98, 114, 114), hence walls.
  cv::Mat picture = Picture();
  picture.at<cv::Vec3b>(94, 150) = cv::Vec3b(99, 102, 100);   // 0.54 of the way to free.
  picture.at<cv::Vec3b>(105, 150) = cv::Vec3b(70, 72, 71);    // 0.38: wall.
  picture.at<cv::Vec3b>(120, 120) = cv::Vec3b(114, 114, 98);  // The outside colour stays outside.
  const FloorPlanTrace trace = TraceFloorPlan(picture, Options());
  const GridLimits& limits = trace.map.limits();
  int free_cells = 0;
  for (double y = World(0, 110).y() + 0.025; y < World(0, 89).y(); y += 0.05) {
    free_cells += trace.map.IsFree(Point2(World(150.25, 0).x(), y));
  }
  // Pixels v = 94..104 are free (1.1 m, 22 cells); the 2 x 2 thickening takes one.
  CHECK(free_cells == 21);
  CHECK(trace.map.cells.at(limits.CellOf(World(120.5, 120.5))) == TerrainCell::kOccupied);
}

TEST_CASE("floor plan tracer: a fixed scale places the picture, and bad markers are errors naming them") {
  FloorPlanTraceOptions options;
  options.markers = {{kBlue, std::nullopt}};
  options.pixels_per_metre = 10.0;
  const FloorPlanTrace trace = TraceFloorPlan(Picture(), options);
  CHECK(trace.metres_per_pixel == doctest::Approx(0.1));
  CHECK_FALSE(trace.rms_residual_m);
  // The hall's lower-left corner (pixel 50, 150) is the origin.
  CHECK(trace.markers[0].world.x() == doctest::Approx(3.05).epsilon(0.01));
  CHECK(trace.markers[0].world.y() == doctest::Approx(1.95).epsilon(0.01));

  options.pixels_per_metre = 0.0;
  CHECK_THROWS_WITH_AS(TraceFloorPlan(Picture(), options), doctest::Contains("at least two markers"), InputError);
  options.markers = {{{250, 0, 250}, Point2(0, 0)}, {kBlue, Point2(1, 1)}};
  CHECK_THROWS_WITH_AS(TraceFloorPlan(Picture(), options), doctest::Contains("fa00fa"), InputError);
}

}  // namespace
}  // namespace rendezvous
