#include "visualizer/trajectory_report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "common/input_error.h"
#include "common/text.h"

namespace rendezvous {
namespace {

constexpr Colour kBackground{255, 255, 255};
constexpr Colour kInk{40, 40, 40};  // Text, legend symbols, scale bar.

// Point-by-point position at `time_s`, linear between samples, clamped to the ends.
Point2 PositionAt(const std::vector<TrajectorySample>& trajectory, double time_s) {
  const auto after = std::lower_bound(
      trajectory.begin(), trajectory.end(), time_s,
      [](const TrajectorySample& sample, double time) { return sample.time_s < time; });
  if (after == trajectory.begin()) return after->pose.position();
  if (after == trajectory.end()) return trajectory.back().pose.position();
  const TrajectorySample& before = *(after - 1);
  const double span = after->time_s - before.time_s;
  const double fraction = span > 0.0 ? (time_s - before.time_s) / span : 1.0;
  return before.pose.position() + fraction * (after->pose.position() - before.pose.position());
}

// True when `robot` is the lowest id of its cluster in `clusters` (or in none).
bool LeadsItsCluster(const std::vector<std::vector<int>>& clusters, int robot) {
  for (const std::vector<int>& cluster : clusters) {
    if (std::find(cluster.begin(), cluster.end(), robot) != cluster.end()) {
      return *std::min_element(cluster.begin(), cluster.end()) == robot;
    }
  }
  return true;
}

// Grey levels: a quarter of the texture memory of colour, for maps of millions of cells.
cv::Mat MapImage(const GroundTruthMap& map) {
  const GridLimits& limits = map.limits();
  cv::Mat image(limits.height, limits.width, CV_8UC1);
  for (int y = 0; y < limits.height; ++y) {
    std::uint8_t* row = image.ptr<std::uint8_t>(limits.height - 1 - y);  // Image row 0 is the top.
    for (int x = 0; x < limits.width; ++x) {
      const TerrainCell cell = map.cells.at(x, y);
      row[x] = cell == TerrainCell::kFree ? 255 : cell == TerrainCell::kOccupied ? 60 : 200;
    }
  }
  return image;
}

std::string Seconds(double seconds) { return std::to_string(std::lround(seconds)) + " s"; }

std::string OutcomeText(const RunOutcome& outcome) {
  const bool team = outcome.robots.size() > 1;
  if (outcome.end_reason == EndReason::kRendezvous && outcome.rendezvous_time_s) {
    return "rendezvous at " + Seconds(*outcome.rendezvous_time_s);
  }
  if (outcome.end_reason == EndReason::kTimeLimit) {
    return team ? "no rendezvous (time limit)" : "time limit at " + Seconds(outcome.sim_time_s);
  }
  if (outcome.end_reason == EndReason::kExplorationComplete) {
    return team ? "no rendezvous (exploration complete)"
                : "exploration complete at " + Seconds(outcome.sim_time_s);
  }
  if (outcome.end_reason == EndReason::kRunning) return "at " + Seconds(outcome.sim_time_s);
  return ToString(outcome.end_reason);
}

// The largest 1, 2 or 5 times a power of ten not above `limit`.
double RoundLength(double limit) {
  const double power = std::pow(10.0, std::floor(std::log10(limit)));
  for (const double factor : {5.0, 2.0}) {
    if (factor * power <= limit) return factor * power;
  }
  return power;
}

std::string LengthText(double metres) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g m", metres);
  return text;
}

// One legend entry: a symbol and its text.
struct LegendEntry {
  enum class Symbol { kLine, kStart, kJoin, kDot, kPatch } symbol;
  Colour colour;
  std::string text;
};

// Sizes in pixels, proportional to the image width.
struct Metrics {
  explicit Metrics(int width_px) : unit(width_px / 1600.0) {}
  double Scaled(double pixels_at_1600, double at_least) const {
    return std::max(at_least, pixels_at_1600 * unit);
  }
  const double unit;
  const double margin = Scaled(24.0, 8.0);
  const double gap = Scaled(12.0, 5.0);
  const double title_height = Scaled(26.0, 11.0);  // Of capitals (Canvas::DrawText).
  const double caption_height = Scaled(19.0, 9.0);
  const double legend_text_height = Scaled(17.0, 8.0);
  const double legend_row_height = Scaled(34.0, 15.0);
  const double legend_symbol_width = Scaled(32.0, 14.0);
  const double legend_spacing = Scaled(28.0, 10.0);
  const double path_width = Scaled(3.0, 2.0);
  const double start_radius = Scaled(10.0, 5.0);
  const double symbol_line_width = Scaled(3.0, 2.0);
  const double cross_half_size = Scaled(10.0, 5.0);
  const double scale_bar_width = Scaled(4.0, 2.0);
  const double frontier_dot_radius = Scaled(2.0, 1.5);
};

void DrawLegendSymbol(Canvas& canvas, const LegendEntry& entry, const Point2& left,
                      const Metrics& metrics) {
  const Point2 middle = left + Point2(0.5 * metrics.legend_symbol_width, 0.0);
  switch (entry.symbol) {
    case LegendEntry::Symbol::kLine:
      canvas.DrawPolyline({left, left + Point2(metrics.legend_symbol_width, 0.0)},
                          metrics.path_width, entry.colour);
      break;
    case LegendEntry::Symbol::kStart:
      canvas.StrokeCircle(middle, metrics.start_radius, metrics.symbol_line_width, entry.colour);
      break;
    case LegendEntry::Symbol::kJoin:
      canvas.DrawCross(middle, metrics.cross_half_size, metrics.symbol_line_width, entry.colour);
      break;
    case LegendEntry::Symbol::kDot:
      canvas.FillCircle(middle, metrics.frontier_dot_radius * 1.6, entry.colour);
      break;
    case LegendEntry::Symbol::kPatch: {
      const double half = 0.35 * metrics.legend_symbol_width;
      canvas.FillRect({middle - Point2(half, half), middle + Point2(half, half)}, entry.colour);
      break;
    }
  }
}

constexpr Colour kVirtualFrontier{110, 30, 150};  // Dark purple: no robot has it.
constexpr double kKnownTint = 0.22, kTraceTint = 0.45;

std::uint8_t Blend(std::uint8_t base, std::uint8_t over, double amount) {
  return static_cast<std::uint8_t>(std::lround(base + amount * (over - base)));
}

// The map image with each exploring robot's knowledge at the snapshot tinted
// in its colour: known free cells lightly, cells its trace covers more.
cv::Mat LayeredMapImage(const GroundTruthMap& map, const cv::Mat& grey, const LayerSnapshot& layers) {
  const GridLimits& limits = map.limits();
  cv::Mat image;
  cv::cvtColor(grey, image, cv::COLOR_GRAY2BGR);
  const auto pixel_of = [&](const Point2& point, int* column, int* row) {
    const int x = static_cast<int>(std::floor((point.x() - limits.origin.x()) / limits.resolution));
    const int y = static_cast<int>(std::floor((point.y() - limits.origin.y()) / limits.resolution));
    if (x < 0 || y < 0 || x >= limits.width || y >= limits.height) return false;
    *column = x;
    *row = limits.height - 1 - y;
    return true;
  };
  const auto tint = [&](int column, int row, const Colour& colour, double amount) {
    cv::Vec3b& pixel = image.at<cv::Vec3b>(row, column);
    pixel = {Blend(pixel[0], colour.b, amount), Blend(pixel[1], colour.g, amount), Blend(pixel[2], colour.r, amount)};
  };
  for (const ClusterLayer& layer : layers.clusters) {
    const Colour colour = PaletteColour(layer.leader);
    // Robot cells may be finer or coarser than the map's: cover each robot cell's extent.
    const int reach = std::max(0, static_cast<int>(std::ceil(0.5 * layers.cell_m / limits.resolution)) - 1);
    cv::Mat known(image.size(), CV_8UC1, cv::Scalar(0));
    for (const Point2& cell : layer.known_free_cells) {
      int column = 0, row = 0;
      if (!pixel_of(cell, &column, &row)) continue;
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
          const int c = column + dx, r = row + dy;
          if (c >= 0 && r >= 0 && c < known.cols && r < known.rows) known.at<std::uint8_t>(r, c) = 1;
        }
      }
    }
    // Cells of a rotated robot map sample the world grid with gaps: close them.
    cv::dilate(known, known, cv::Mat::ones(3, 3, CV_8UC1));
    cv::Mat traced(image.size(), CV_8UC1, cv::Scalar(0));
    const int radius = static_cast<int>(std::lround(layers.trace_radius_m / limits.resolution));
    for (const Point2& pose : layer.trace_poses) {
      int column = 0, row = 0;
      if (pixel_of(pose, &column, &row)) cv::circle(traced, {column, row}, radius, cv::Scalar(1), cv::FILLED);
    }
    for (int row = 0; row < image.rows; ++row) {
      for (int column = 0; column < image.cols; ++column) {
        if (known.at<std::uint8_t>(row, column) == 0) continue;
        tint(column, row, colour, traced.at<std::uint8_t>(row, column) ? kTraceTint : kKnownTint);
      }
    }
  }
  return image;
}

}  // namespace

std::vector<ReportedPath> ReportedPaths(const RunOutcome& outcome) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<ReportedPath> paths;
  for (const RobotOutcome& robot : outcome.robots) {
    ReportedPath& path = paths.emplace_back();
    if (robot.trajectory.empty()) continue;
    // The spans of time while the robot led: alone from the start, until a
    // merge puts a lower id in its cluster, again after a split leaves it lowest.
    std::vector<std::pair<double, double>> spans;
    std::optional<double> leading_since = -kInfinity;
    for (const ClusterEvent& event : outcome.cluster_events) {
      const bool leads = LeadsItsCluster(event.clusters, robot.id);
      if (leading_since && !leads) {
        spans.emplace_back(*leading_since, event.time_s);
        path.joins.push_back(PositionAt(robot.trajectory, event.time_s));
        leading_since.reset();
      } else if (!leading_since && leads) {
        leading_since = event.time_s;
      }
    }
    if (leading_since) spans.emplace_back(*leading_since, kInfinity);
    for (const auto& [from, to] : spans) {
      std::vector<Point2>& piece = path.pieces.emplace_back();
      if (std::isfinite(from)) piece.push_back(PositionAt(robot.trajectory, from));
      for (const TrajectorySample& sample : robot.trajectory) {
        if (sample.time_s > from && sample.time_s < to) piece.push_back(sample.pose.position());
      }
      if (std::isfinite(to)) piece.push_back(PositionAt(robot.trajectory, to));
    }
  }
  return paths;
}

ReportImage RenderReport(const GroundTruthMap& map, const std::vector<RunOutcome>& outcomes,
                         const std::vector<std::string>& labels,
                         const TrajectoryReportOptions& options) {
  if (options.width_px < 320 || options.width_px > 4096) {
    throw InputError("report width " + std::to_string(options.width_px) +
                     " px: expected 320 to 4096");
  }
  if (outcomes.empty() || labels.size() != outcomes.size()) {
    throw InputError("report: " + std::to_string(outcomes.size()) + " runs but " +
                     std::to_string(labels.size()) + " labels");
  }
  const Metrics metrics(options.width_px);
  const GridLimits& limits = map.limits();
  const WorldRect world{limits.origin,
                        limits.origin + limits.resolution * Point2(limits.width, limits.height)};
  const Point2 world_size = world.max - world.min;

  // Layout, top to bottom: title, a caption per panel, the maps side by side, the legend.
  const int panel_count = static_cast<int>(outcomes.size());
  const double panel_width = (options.width_px - metrics.margin * (panel_count + 1)) / panel_count;
  const double pixels_per_metre = panel_width / world_size.x();
  const double panel_height = world_size.y() * pixels_per_metre;
  // Lines of text get room for descenders; their anchors sit a little above the middle.
  const double title_line = 1.6 * metrics.title_height, caption_line = 1.6 * metrics.caption_height;
  const double title_y = metrics.margin + 0.5 * title_line - 0.2 * metrics.title_height;
  const double caption_top = metrics.margin + title_line + 0.5 * metrics.gap;
  const double caption_y = caption_top + 0.5 * caption_line - 0.2 * metrics.caption_height;
  const double panel_top = caption_top + caption_line + 0.5 * metrics.gap;

  size_t robot_count = 0;
  for (const RunOutcome& outcome : outcomes)
    robot_count = std::max(robot_count, outcome.robots.size());
  std::vector<LegendEntry> entries;
  for (size_t robot = 0; robot < robot_count; ++robot) {
    entries.push_back({LegendEntry::Symbol::kLine, PaletteColour(static_cast<int>(robot)),
                       "robot " + std::to_string(robot)});
  }
  entries.push_back({LegendEntry::Symbol::kStart, kInk, "start"});
  if (robot_count > 1) entries.push_back({LegendEntry::Symbol::kJoin, kInk, "joins a cluster"});
  const bool any_layers = std::any_of(outcomes.begin(), outcomes.end(),
                                      [](const RunOutcome& outcome) { return outcome.layers.has_value(); });
  if (any_layers) {
    const Colour first = PaletteColour(0), white{255, 255, 255};
    const auto tinted = [&](double amount) {
      return Colour{Blend(white.r, first.r, amount), Blend(white.g, first.g, amount), Blend(white.b, first.b, amount)};
    };
    entries.push_back({LegendEntry::Symbol::kPatch, tinted(kKnownTint), "known to the explorer"});
    entries.push_back({LegendEntry::Symbol::kPatch, tinted(kTraceTint), "its trace"});
    entries.push_back({LegendEntry::Symbol::kDot, first, "real frontier"});
    entries.push_back({LegendEntry::Symbol::kDot, kVirtualFrontier, "virtual frontier"});
  }

  const double bar_metres = RoundLength(0.2 * world_size.x());
  const std::string bar_text = LengthText(bar_metres);
  const double bar_pixels = bar_metres * pixels_per_metre;
  const double bar_extent =
      Canvas::TextWidth(bar_text, metrics.legend_text_height) + metrics.gap + bar_pixels;

  // Legend entries flow into rows left of the scale bar.
  const double legend_top = panel_top + panel_height + metrics.gap;
  const double row_limit = options.width_px - 2.0 * metrics.margin - bar_extent - metrics.gap;
  std::vector<Point2> entry_positions;
  double x = metrics.margin;
  int row = 0;
  for (const LegendEntry& entry : entries) {
    const double entry_width = metrics.legend_symbol_width + metrics.gap +
                               Canvas::TextWidth(entry.text, metrics.legend_text_height);
    if (x > metrics.margin && x + entry_width > metrics.margin + row_limit) {
      x = metrics.margin;
      ++row;
    }
    entry_positions.emplace_back(x, legend_top + (row + 0.5) * metrics.legend_row_height);
    x += entry_width + metrics.legend_spacing;
  }
  const int height = static_cast<int>(
      std::ceil(legend_top + (row + 1) * metrics.legend_row_height + metrics.margin));

  Canvas canvas(options.backend, {options.width_px, height}, kBackground);
  ReportImage report;
  const cv::Mat map_image = MapImage(map);
  for (int panel = 0; panel < panel_count; ++panel) {
    const double left = metrics.margin + panel * (panel_width + metrics.margin);
    const View view(world, cv::Rect2d(left, panel_top, panel_width, panel_height));
    report.panels.push_back(view);
    canvas.SetView(view);
    const RunOutcome& outcome = outcomes[panel];
    canvas.DrawImage(outcome.layers ? LayeredMapImage(map, map_image, *outcome.layers) : map_image, world);
    if (outcome.layers) {
      for (const ClusterLayer& layer : outcome.layers->clusters) {
        for (const Point2& cell : layer.frontier_cells) {
          canvas.FillCircle(cell, metrics.frontier_dot_radius, PaletteColour(layer.leader));
        }
        for (const Point2& cell : layer.virtual_frontier_cells) {
          canvas.FillCircle(cell, metrics.frontier_dot_radius, kVirtualFrontier);
        }
      }
    }
    const std::vector<ReportedPath> paths = ReportedPaths(outcome);
    for (size_t robot = 0; robot < paths.size(); ++robot) {
      for (const std::vector<Point2>& piece : paths[robot].pieces) {
        canvas.DrawPolyline(piece, metrics.path_width, PaletteColour(outcome.robots[robot].id));
      }
    }
    for (const RobotOutcome& robot : outcome.robots) {
      canvas.StrokeCircle(robot.start.position(), metrics.start_radius, metrics.symbol_line_width,
                          PaletteColour(robot.id));
    }
    for (size_t robot = 0; robot < paths.size(); ++robot) {
      for (const Point2& join : paths[robot].joins) {
        canvas.DrawCross(join, metrics.cross_half_size, metrics.symbol_line_width,
                         PaletteColour(outcome.robots[robot].id));
      }
    }
    canvas.SetView(View());
    const std::string caption =
        labels[panel].empty() ? OutcomeText(outcome) : labels[panel] + ": " + OutcomeText(outcome);
    canvas.DrawText({left, caption_y}, caption, metrics.caption_height, kInk);
  }

  std::string title = options.title;
  if (title.empty()) {
    title =
        map.name + ", " + std::to_string(robot_count) + (robot_count == 1 ? " robot" : " robots");
    if (options.seed) title += ", seed " + std::to_string(*options.seed);
  }
  canvas.DrawText({metrics.margin, title_y}, title, metrics.title_height, kInk);
  for (size_t index = 0; index < entries.size(); ++index) {
    DrawLegendSymbol(canvas, entries[index], entry_positions[index], metrics);
    canvas.DrawText(entry_positions[index] + Point2(metrics.legend_symbol_width + metrics.gap, 0.0),
                    entries[index].text, metrics.legend_text_height, kInk);
  }
  // The scale bar: right-aligned on the legend's first row, its length written to its left.
  const double bar_y = legend_top + 0.5 * metrics.legend_row_height;
  const double bar_right = options.width_px - metrics.margin;
  const Point2 bar_left(bar_right - bar_pixels, bar_y);
  const double tick = 0.5 * metrics.legend_text_height;
  canvas.DrawPolyline({bar_left + Point2(0.0, -tick), bar_left, Point2(bar_right, bar_y),
                       Point2(bar_right, bar_y - tick)},
                      metrics.scale_bar_width, kInk);
  canvas.DrawText(bar_left - Point2(metrics.gap, 0.0), bar_text, metrics.legend_text_height, kInk,
                  TextAlign::kRight);
  report.image = canvas.Finish();
  return report;
}

void WriteTrajectoryReport(const GroundTruthMap& map, const RunOutcome& outcome,
                           const TrajectoryReportOptions& options, const std::string& png_path) {
  WritePngAtomically(RenderReport(map, {outcome}, {options.method}, options).image, png_path);
}

void WriteComparisonReport(const GroundTruthMap& map, const std::vector<RunOutcome>& outcomes,
                           const std::vector<std::string>& labels,
                           const TrajectoryReportOptions& options, const std::string& png_path) {
  WritePngAtomically(RenderReport(map, outcomes, labels, options).image, png_path);
}

RunOutcome OutcomeAt(const RunOutcome& outcome, double time_s) {
  RunOutcome at = outcome;
  at.end_reason = EndReason::kRunning;
  at.rendezvous_time_s.reset();
  at.sim_time_s = std::min(time_s, outcome.sim_time_s);
  if (time_s >= outcome.sim_time_s) return outcome;
  for (RobotOutcome& robot : at.robots) {
    const auto later = std::upper_bound(robot.trajectory.begin(), robot.trajectory.end(), time_s,
                                        [](double time, const TrajectorySample& sample) { return time < sample.time_s; });
    robot.trajectory.erase(later, robot.trajectory.end());
  }
  const auto later = std::upper_bound(at.cluster_events.begin(), at.cluster_events.end(), time_s,
                                      [](double time, const ClusterEvent& event) { return time < event.time_s; });
  at.cluster_events.erase(later, at.cluster_events.end());
  return at;
}

int WriteTrajectoryFrames(const GroundTruthMap& map, const RunOutcome& outcome, const TrajectoryReportOptions& options,
                          double period_s, const std::string& directory) {
  if (!(period_s > 0.0) || outcome.sim_time_s / period_s > 10000.0) {
    throw InputError("--frames-every: value " + FormatNumber(period_s) +
                     " must be > 0 and give at most 10000 frames for " + Seconds(outcome.sim_time_s));
  }
  int frame = 0;
  for (double time_s = period_s;; time_s += period_s) {
    const bool last = time_s >= outcome.sim_time_s;
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.png", ++frame);
    WriteTrajectoryReport(map, last ? outcome : OutcomeAt(outcome, time_s), options, directory + name);
    if (last) return frame;
  }
}

}  // namespace rendezvous
