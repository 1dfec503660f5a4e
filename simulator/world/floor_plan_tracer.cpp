#include "simulator/world/floor_plan_tracer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/QR>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/input_error.h"
#include "common/text.h"

namespace rendezvous {
namespace {

enum PixelClass : std::uint8_t { kFreePixel = 0, kOutsidePixel = 1, kWallPixel = 2 };

int SquaredDistance(const cv::Vec3b& bgr, const Rgb& rgb) {
  const int dr = bgr[2] - rgb[0], dg = bgr[1] - rgb[1], db = bgr[0] - rgb[2];
  return dr * dr + dg * dg + db * db;
}

// A pixel this close (squared, per-channel units) to the segment between the
// wall and free colours is an anti-aliased wall edge (wall below halfway,
// free above), unless it is that close to the outside colour too.
constexpr int kBlendMaxSquaredDistance = 8 * 8;

// Where `bgr` lies between the wall (0) and free (1) colours, when it lies
// within kBlendMaxSquaredDistance of the segment between them.
std::optional<double> WallFreeBlend(const cv::Vec3b& bgr, const FloorPlanTraceOptions& options) {
  double along = 0.0, length_squared = 0.0;
  for (int channel = 0; channel < 3; ++channel) {
    const double axis = options.free_colour[channel] - options.wall_colour[channel];
    along += (bgr[2 - channel] - options.wall_colour[channel]) * axis;
    length_squared += axis * axis;
  }
  if (length_squared == 0.0) return std::nullopt;
  const double t = std::clamp(along / length_squared, 0.0, 1.0);
  double squared = 0.0;
  for (int channel = 0; channel < 3; ++channel) {
    const double on_segment =
        options.wall_colour[channel] + t * (options.free_colour[channel] - options.wall_colour[channel]);
    squared += (bgr[2 - channel] - on_segment) * (bgr[2 - channel] - on_segment);
  }
  if (squared > kBlendMaxSquaredDistance) return std::nullopt;
  return t;
}

// The largest 8-connected blob of pixels within the tolerance of `colour`.
TracedMarker LocateMarker(const cv::Mat& bgr, const Rgb& colour, int tolerance) {
  cv::Mat mask(bgr.rows, bgr.cols, CV_8U, cv::Scalar(0));
  for (int v = 0; v < bgr.rows; ++v) {
    for (int u = 0; u < bgr.cols; ++u) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(v, u);
      if (std::abs(p[2] - colour[0]) <= tolerance && std::abs(p[1] - colour[1]) <= tolerance &&
          std::abs(p[0] - colour[2]) <= tolerance) {
        mask.at<std::uint8_t>(v, u) = 1;
      }
    }
  }
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  for (int label = 1; label < count; ++label) {
    if (best == 0 || stats.at<int>(label, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = label;
  }
  if (best == 0) throw InputError("--marker: colour " + HexOf(colour) + " appears nowhere in the picture");
  TracedMarker marker;
  marker.colour = colour;
  marker.pixel = Point2(centroids.at<double>(best, 0) + 0.5, centroids.at<double>(best, 1) + 0.5);
  marker.radius_px = std::sqrt(stats.at<int>(best, cv::CC_STAT_AREA) / M_PI);
  return marker;
}

// Least squares for x = a u + b_x, y = -a v + b_y over the markers with a world position.
void FitFrame(const std::vector<FloorPlanMarker>& given, FloorPlanTrace* trace) {
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> values;
  for (size_t i = 0; i < given.size(); ++i) {
    if (!given[i].world) continue;
    const Point2& pixel = trace->markers[i].pixel;
    rows.push_back({pixel.x(), 1.0, 0.0});
    values.push_back(given[i].world->x());
    rows.push_back({-pixel.y(), 0.0, 1.0});
    values.push_back(given[i].world->y());
  }
  Eigen::MatrixXd design(static_cast<int>(rows.size()), 3);
  Eigen::VectorXd target(static_cast<int>(values.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    design.row(static_cast<int>(i)) = rows[i].transpose();
    target(static_cast<int>(i)) = values[i];
  }
  const Eigen::Vector3d solution = design.colPivHouseholderQr().solve(target);
  if (!(solution(0) > 0.0) || !std::isfinite(solution(0))) {
    throw InputError("--marker: the markers' pixel and world positions give no valid scale (a = " +
                     FormatNumber(solution(0)) + " m/px)");
  }
  trace->metres_per_pixel = solution(0);
  trace->offset = Point2(solution(1), solution(2));
  for (TracedMarker& marker : trace->markers) marker.world = trace->WorldOfPixel(marker.pixel);
  double sum_squared = 0.0, worst = 0.0;
  int count = 0;
  for (size_t i = 0; i < given.size(); ++i) {
    if (!given[i].world) continue;
    const double residual = (trace->markers[i].world - *given[i].world).norm();
    trace->markers[i].residual_m = residual;
    sum_squared += residual * residual;
    worst = std::max(worst, residual);
    ++count;
  }
  trace->rms_residual_m = std::sqrt(sum_squared / count);
  trace->max_residual_m = worst;
}

// Free components of at least `min_cells` cells (8-connected); smaller ones
// are cleared from `free_mask` when `drop_small`.
int CountFreeComponents(cv::Mat* free_mask, int min_cells, bool drop_small) {
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(*free_mask, labels, stats, centroids, 8, CV_32S);
  int large = 0;
  std::vector<bool> keep(count, false);
  for (int label = 1; label < count; ++label) {
    keep[label] = stats.at<int>(label, cv::CC_STAT_AREA) >= min_cells;
    large += keep[label];
  }
  if (drop_small) {
    for (int v = 0; v < free_mask->rows; ++v) {
      for (int u = 0; u < free_mask->cols; ++u) {
        if (!keep[labels.at<int>(v, u)]) free_mask->at<std::uint8_t>(v, u) = 0;
      }
    }
  }
  return large;
}

}  // namespace

std::string HexOf(const Rgb& colour) {
  char text[8];
  std::snprintf(text, sizeof text, "%02x%02x%02x", colour[0], colour[1], colour[2]);
  return text;
}

FloorPlanTrace TraceFloorPlan(const cv::Mat& bgr, const FloorPlanTraceOptions& options) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw InputError("the picture is empty or not an 8-bit colour image");
  if (!(options.pixels_per_metre >= 0.0) || !std::isfinite(options.pixels_per_metre)) {
    throw InputError("--pixels-per-metre: value " + FormatNumber(options.pixels_per_metre) + " must be > 0");
  }
  if (!(options.resolution_m >= 0.001 && options.resolution_m <= 10.0)) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", options.resolution_m);
    throw InputError(std::string("--resolution: value ") + value + " must be in 0.001 .. 10 m");
  }
  FloorPlanTrace trace;
  for (const FloorPlanMarker& marker : options.markers) {
    trace.markers.push_back(LocateMarker(bgr, marker.colour, options.marker_colour_tolerance));
  }

  // Pixel classes, with the markers painted over as free.
  cv::Mat classes(bgr.rows, bgr.cols, CV_8U);
  const Rgb white{255, 255, 255};
  for (int v = 0; v < bgr.rows; ++v) {
    for (int u = 0; u < bgr.cols; ++u) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(v, u);
      const int free = SquaredDistance(p, options.free_colour);
      const int outside = std::min(SquaredDistance(p, options.outside_colour), SquaredDistance(p, white));
      const int wall = SquaredDistance(p, options.wall_colour);
      const std::optional<double> blend = WallFreeBlend(p, options);
      if (blend && SquaredDistance(p, options.outside_colour) > kBlendMaxSquaredDistance) {
        classes.at<std::uint8_t>(v, u) = *blend < 0.5 ? kWallPixel : kFreePixel;
      } else {
        classes.at<std::uint8_t>(v, u) =
            free <= outside && free <= wall ? kFreePixel : (outside <= wall ? kOutsidePixel : kWallPixel);
      }
    }
  }
  for (TracedMarker& marker : trace.markers) {
    // The blob, its dark outline and its anti-aliased rim become free; what
    // the marker hides is taken to be free floor, so pixels on a ring just
    // outside the disc that are not free are reported.
    const double radius = marker.radius_px + 4.5;
    for (int v = static_cast<int>(marker.pixel.y() - radius - 2); v <= marker.pixel.y() + radius + 2; ++v) {
      for (int u = static_cast<int>(marker.pixel.x() - radius - 2); u <= marker.pixel.x() + radius + 2; ++u) {
        if (v < 0 || u < 0 || v >= bgr.rows || u >= bgr.cols) continue;
        const double distance = (Point2(u + 0.5, v + 0.5) - marker.pixel).norm();
        if (distance <= radius) {
          classes.at<std::uint8_t>(v, u) = kFreePixel;
        } else if (distance <= radius + 1.5) {
          marker.rim_pixels += 1;
          marker.rim_pixels_not_free += classes.at<std::uint8_t>(v, u) != kFreePixel;
        }
      }
    }
  }

  // The frame.
  const int placed = static_cast<int>(std::count_if(options.markers.begin(), options.markers.end(),
                                                    [](const FloorPlanMarker& marker) { return marker.world; }));
  cv::Mat free_pixels = classes == kFreePixel;
  if (cv::countNonZero(free_pixels) == 0) {
    throw InputError("the picture has no pixel of the free colour " + HexOf(options.free_colour));
  }
  if (placed >= 2) {
    FitFrame(options.markers, &trace);
  } else if (options.pixels_per_metre > 0.0) {
    trace.metres_per_pixel = 1.0 / options.pixels_per_metre;
  } else {
    throw InputError("--marker: at least two markers need a world position (COLOUR=X,Y), or give --pixels-per-metre");
  }
  // The map covers the free space without its thin lines and small islands
  // (the anti-aliased edges of text and frame lines are free-coloured too).
  free_pixels /= 255;
  cv::morphologyEx(free_pixels, free_pixels, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
  const double pixel_area = trace.metres_per_pixel * trace.metres_per_pixel;
  CountFreeComponents(&free_pixels, static_cast<int>(std::ceil(options.min_free_component_m2 / pixel_area)), true);
  const cv::Rect free_box = cv::boundingRect(free_pixels);
  if (free_box.area() == 0) throw InputError("no free area of at least " + FormatNumber(options.min_free_component_m2) + " m^2");
  if (placed < 2) {
    trace.offset = Point2(-trace.metres_per_pixel * free_box.x, trace.metres_per_pixel * (free_box.y + free_box.height));
    for (TracedMarker& marker : trace.markers) marker.world = trace.WorldOfPixel(marker.pixel);
  }

  // Resampling: the free space's box plus the margin, cell-aligned.
  const double resolution = options.resolution_m;
  const Point2 top_left = trace.WorldOfPixel(Point2(free_box.x, free_box.y));
  const Point2 bottom_right = trace.WorldOfPixel(Point2(free_box.x + free_box.width, free_box.y + free_box.height));
  GridLimits limits;
  limits.resolution = resolution;
  limits.origin = Point2(std::floor((top_left.x() - options.margin_m) / resolution) * resolution,
                         std::floor((bottom_right.y() - options.margin_m) / resolution) * resolution);
  limits.width = static_cast<int>(std::ceil((bottom_right.x() + options.margin_m - limits.origin.x()) / resolution));
  limits.height = static_cast<int>(std::ceil((top_left.y() + options.margin_m - limits.origin.y()) / resolution));
  constexpr long kMaxCells = 200L * 1000 * 1000;
  if (limits.width <= 0 || limits.height <= 0 || static_cast<long>(limits.width) * limits.height > kMaxCells) {
    throw InputError("--resolution: value " + FormatNumber(resolution) + " m gives a map of " +
                     std::to_string(limits.width) + " x " + std::to_string(limits.height) + " cells");
  }
  // Row r of these masks is cell row height - 1 - r (image order, top first).
  cv::Mat cell_class(limits.height, limits.width, CV_8U, cv::Scalar(kOutsidePixel));
  for (int r = 0; r < limits.height; ++r) {
    for (int c = 0; c < limits.width; ++c) {
      const Point2 pixel = trace.PixelOfWorld(limits.CenterOf({c, limits.height - 1 - r}));
      const int u = static_cast<int>(std::floor(pixel.x())), v = static_cast<int>(std::floor(pixel.y()));
      if (u >= 0 && v >= 0 && u < classes.cols && v < classes.rows) cell_class.at<std::uint8_t>(r, c) = classes.at<std::uint8_t>(v, u);
    }
  }
  // Masks are 0/1 (comparisons give 0/255).
  cv::Mat free_mask = (cell_class == kFreePixel) / 255;
  const int min_cells = static_cast<int>(std::ceil(options.min_free_component_m2 / (resolution * resolution)));
  trace.free_components_before = CountFreeComponents(&free_mask, min_cells, /*drop_small=*/true);
  // Walls: wall pixels, and outside cells touching free space (a dropped free
  // island is outside); then one more cell into the free space toward +x and
  // -y (a 2 x 2 dilation): every wall at least two cells thick, no diagonal
  // gap, and a doorway one cell narrower.
  const cv::Mat ring = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::Mat near_free, near_wall;
  cv::dilate(free_mask, near_free, ring);
  const cv::Mat walls = (cell_class == kWallPixel) / 255 | ((cell_class == kOutsidePixel) / 255 & near_free);
  cv::dilate(walls, near_wall, cv::getStructuringElement(cv::MORPH_RECT, {2, 2}));
  const cv::Mat thick_walls = walls | (free_mask & near_wall);
  free_mask &= 1 - near_wall;
  trace.free_components_after = CountFreeComponents(&free_mask, min_cells, /*drop_small=*/false);
  if (cv::countNonZero(free_mask) == 0) throw InputError("no free space is left after thickening the walls");

  trace.map.cells = Grid<TerrainCell>(limits, TerrainCell::kUnknown);
  long free_cells = 0;
  for (int r = 0; r < limits.height; ++r) {
    for (int c = 0; c < limits.width; ++c) {
      TerrainCell& cell = trace.map.cells.at(c, limits.height - 1 - r);
      if (free_mask.at<std::uint8_t>(r, c)) {
        cell = TerrainCell::kFree;
        ++free_cells;
      } else if (thick_walls.at<std::uint8_t>(r, c)) {
        cell = TerrainCell::kOccupied;
      }
    }
  }
  trace.free_area_m2 = free_cells * resolution * resolution;
  return trace;
}

cv::Mat DrawTraceOverlay(const cv::Mat& bgr, const FloorPlanTrace& trace, const std::vector<Point2>& points) {
  cv::Mat overlay = bgr.clone();
  const GridLimits& limits = trace.map.limits();
  for (int v = 0; v < overlay.rows; ++v) {
    for (int u = 0; u < overlay.cols; ++u) {
      const CellIndex cell = limits.CellOf(trace.WorldOfPixel(Point2(u + 0.5, v + 0.5)));
      cv::Vec3b& p = overlay.at<cv::Vec3b>(v, u);
      const TerrainCell terrain = limits.Contains(cell) ? trace.map.cells.at(cell) : TerrainCell::kUnknown;
      if (terrain == TerrainCell::kOccupied) {
        p = cv::Vec3b(static_cast<std::uint8_t>(p[0] / 3), static_cast<std::uint8_t>(p[1] / 3),
                      static_cast<std::uint8_t>(170 + p[2] / 3));
      } else if (terrain == TerrainCell::kUnknown) {
        p = cv::Vec3b(static_cast<std::uint8_t>(p[0] / 2), static_cast<std::uint8_t>(p[1] / 2),
                      static_cast<std::uint8_t>(p[2] / 2));
      }
    }
  }
  for (const TracedMarker& marker : trace.markers) {
    const Point2 pixel = trace.PixelOfWorld(marker.world);
    cv::circle(overlay, cv::Point(static_cast<int>(pixel.x()), static_cast<int>(pixel.y())),
               static_cast<int>(marker.radius_px + 4), cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
  }
  for (const Point2& point : points) {
    const Point2 pixel = trace.PixelOfWorld(point);
    const bool free = trace.map.IsFree(point);
    const cv::Point centre(static_cast<int>(pixel.x()), static_cast<int>(pixel.y()));
    const cv::Scalar colour = free ? cv::Scalar(0, 160, 0) : cv::Scalar(255, 0, 255);
    cv::line(overlay, centre - cv::Point(6, 6), centre + cv::Point(6, 6), colour, 2, cv::LINE_AA);
    cv::line(overlay, centre - cv::Point(6, -6), centre + cv::Point(6, -6), colour, 2, cv::LINE_AA);
  }
  return overlay;
}

}  // namespace rendezvous
