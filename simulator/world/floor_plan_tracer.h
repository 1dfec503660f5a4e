// Tracing a floor-plan picture into a ground-truth map: a rendered occupancy
// map (such as the first frame of a result video: light free space, a dark
// outside, thin dark walls, coloured robot markers) becomes a map_server map
// in the picture's world frame.
//
// Each pixel is classed by its nearest reference colour (free, outside, wall;
// white counts as outside), except the anti-aliased edges of walls: a grey
// close to the segment between the wall and free colours (and not to the
// outside colour) is wall below halfway and free above, so doorways keep
// their drawn width. The world frame comes from markers: the largest
// blob of each marker colour is a robot drawn at a known world position, and
// scale and offset (x = a u + b_x, y = -a v + b_y, one scale for both axes,
// image rows growing downward) are fitted to them by least squares, with the
// residual reported; without world positions a fixed scale may be given
// instead. Markers are painted over as free space (a robot stands on free
// floor; a marker touching a wall is reported). The picture is then
// resampled at the map resolution (each cell takes its centre's pixel), free
// islands smaller than a minimum area are dropped, outside cells that touch
// free space become walls, and every wall grows by one cell toward +x and -y
// (a 2 x 2 dilation into the free space), so that a wall drawn one pixel
// wide is at least two cells thick and diagonal walls have no gaps a ray or
// a robot could slip through. Doorways lose one cell; the free components
// are counted before and after, so a doorway the thickening closed shows up.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "simulator/world/ground_truth_map.h"

namespace cv {
class Mat;
}

namespace rendezvous {

using Rgb = std::array<int, 3>;

// "rrggbb", as --marker takes it.
std::string HexOf(const Rgb& colour);

struct FloorPlanMarker {
  Rgb colour{};
  std::optional<Point2> world;  // Where the robot drawn in this colour stands; unset: only located.
};

struct FloorPlanTraceOptions {
  double resolution_m = 0.05;
  // Reference colours, as measured on the authors' frames (matplotlib's
  // greys of a free/unknown/occupied map).
  Rgb free_colour{189, 190, 186};
  Rgb outside_colour{98, 114, 114};
  Rgb wall_colour{0, 0, 0};
  std::vector<FloorPlanMarker> markers;
  // > 0: the picture's scale, used when fewer than two markers have a world
  // position (the frame is then placed with its lower-left free pixel at 0, 0).
  double pixels_per_metre = 0.0;
  int marker_colour_tolerance = 30;  // Max per-channel difference of a marker pixel.
  double min_free_component_m2 = 1.0;
  double margin_m = 1.0;  // Kept around the free space's bounding box.
};

struct TracedMarker {
  Rgb colour{};
  Point2 pixel = Point2::Zero();  // Blob centroid, in pixel units (pixel i spans [i, i+1)).
  double radius_px = 0.0;
  // Pixels on a ring just outside the painted-over disc, and how many of
  // them are not free: a marker drawn over a wall hides part of it.
  int rim_pixels = 0;
  int rim_pixels_not_free = 0;
  Point2 world = Point2::Zero();  // The fitted position.
  std::optional<double> residual_m;  // Fitted minus given, when given.
};

struct FloorPlanTrace {
  GroundTruthMap map;
  double metres_per_pixel = 0.0;      // a
  Point2 offset = Point2::Zero();     // (b_x, b_y)
  std::vector<TracedMarker> markers;
  std::optional<double> rms_residual_m;  // Over markers with a world position.
  std::optional<double> max_residual_m;
  // Free components of at least min_free_component_m2, before and after the thickening.
  int free_components_before = 0;
  int free_components_after = 0;
  double free_area_m2 = 0.0;

  Point2 WorldOfPixel(const Point2& pixel) const {
    return {metres_per_pixel * pixel.x() + offset.x(), -metres_per_pixel * pixel.y() + offset.y()};
  }
  Point2 PixelOfWorld(const Point2& world) const {
    return {(world.x() - offset.x()) / metres_per_pixel, (offset.y() - world.y()) / metres_per_pixel};
  }
};

// `bgr` is an 8-bit, 3-channel OpenCV image (as cv::imread gives). Throws
// InputError naming the marker or option when a marker colour is not found,
// the fit is degenerate, or no free space is left.
FloorPlanTrace TraceFloorPlan(const cv::Mat& bgr, const FloorPlanTraceOptions& options);

// The picture with the trace laid over it, for checking by eye: walls red,
// outside darkened, free untouched; fitted markers as circles and `points`
// (world positions, e.g. other start poses) as crosses, green on free cells,
// magenta elsewhere.
cv::Mat DrawTraceOverlay(const cv::Mat& bgr, const FloorPlanTrace& trace, const std::vector<Point2>& points);

}  // namespace rendezvous
