// `rendezvous map trace`: a floor-plan picture into a ROS map
// (simulator/world/floor_plan_tracer.h).
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "simulator/world/floor_plan_tracer.h"
#include "simulator/world/map_description.h"
#include "simulator/world/map_io.h"
#include "visualizer/canvas.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

// "X,Y" in metres; throws InputError naming `option` and the value.
Point2 ParsePoint(const std::string& option, const std::string& text) {
  const size_t comma = text.find(',');
  try {
    size_t used_x = 0, used_y = 0;
    if (comma != std::string::npos) {
      const double x = std::stod(text.substr(0, comma), &used_x);
      const double y = std::stod(text.substr(comma + 1), &used_y);
      if (used_x == comma && used_y == text.size() - comma - 1 && std::isfinite(x) && std::isfinite(y)) return {x, y};
    }
  } catch (const std::exception&) {
  }
  throw InputError(option + ": value '" + text + "' must be X,Y in metres");
}

// "RRGGBB" or "RRGGBB=X,Y".
FloorPlanMarker ParseMarker(const std::string& text) {
  const size_t equals = text.find('=');
  const std::string hex = text.substr(0, equals);
  FloorPlanMarker marker;
  if (hex.size() != 6 || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    throw InputError("--marker: value '" + text + "' must be RRGGBB or RRGGBB=X,Y");
  }
  for (int i = 0; i < 3; ++i) marker.colour[i] = std::stoi(hex.substr(2 * i, 2), nullptr, 16);
  if (equals != std::string::npos) marker.world = ParsePoint("--marker", text.substr(equals + 1));
  return marker;
}

}  // namespace

int TraceMapCommand(const TraceMapOptions& options) {
  FloorPlanTraceOptions trace_options;
  trace_options.resolution_m = options.resolution_m;
  trace_options.pixels_per_metre = options.pixels_per_metre;
  for (const std::string& text : options.markers) trace_options.markers.push_back(ParseMarker(text));
  std::vector<Point2> checks;
  for (const std::string& text : options.check_points) checks.push_back(ParsePoint("--check", text));
  std::error_code error;
  if (!fs::is_regular_file(options.image_path, error)) throw InputError(options.image_path + ": not a readable file");
  // Every output's directory must exist before anything is traced or written.
  for (const auto& [option, path] : {std::pair<const char*, const std::string&>{"--out", options.output_yaml},
                                     {"--overlay", options.overlay_png},
                                     {"--report", options.report_json}}) {
    const fs::path directory = fs::path(path).parent_path();
    if (!path.empty() && !directory.empty() && !fs::is_directory(directory, error)) {
      throw InputError(std::string(option) + ": directory '" + directory.string() + "' of '" + path + "' does not exist");
    }
  }
  const cv::Mat image = cv::imread(options.image_path, cv::IMREAD_COLOR);
  if (image.empty()) throw InputError(options.image_path + ": not a picture OpenCV can decode");
  FloorPlanTrace trace;
  try {
    trace = TraceFloorPlan(image, trace_options);
  } catch (const InputError& failure) {
    throw InputError(options.image_path + ": " + failure.what());
  }
  trace.map.name = fs::path(options.output_yaml).stem().string();

  nlohmann::json report;
  report["image"] = options.image_path;
  report["metres_per_pixel"] = trace.metres_per_pixel;
  report["pixels_per_metre"] = 1.0 / trace.metres_per_pixel;
  report["offset_m"] = {trace.offset.x(), trace.offset.y()};
  report["rms_residual_m"] = trace.rms_residual_m ? nlohmann::json(*trace.rms_residual_m) : nlohmann::json();
  report["max_residual_m"] = trace.max_residual_m ? nlohmann::json(*trace.max_residual_m) : nlohmann::json();
  report["free_components_before_thickening"] = trace.free_components_before;
  report["free_components_after_thickening"] = trace.free_components_after;
  report["markers"] = nlohmann::json::array();
  std::printf("%s: %.3f px/m (%.4f m/px), offset (%.2f, %.2f) m\n", options.image_path.c_str(),
              1.0 / trace.metres_per_pixel, trace.metres_per_pixel, trace.offset.x(), trace.offset.y());
  for (size_t i = 0; i < trace.markers.size(); ++i) {
    const TracedMarker& marker = trace.markers[i];
    const std::string hex = HexOf(marker.colour);
    std::printf("  marker %s at pixel (%.1f, %.1f): world (%.2f, %.2f)", hex.c_str(), marker.pixel.x(), marker.pixel.y(),
                marker.world.x(), marker.world.y());
    if (marker.residual_m) std::printf(", residual %.2f m", *marker.residual_m);
    if (marker.rim_pixels_not_free > 0) {
      std::printf(", %d of %d pixels around it not free (it may hide a wall)", marker.rim_pixels_not_free,
                  marker.rim_pixels);
    }
    std::printf("%s\n", trace.map.IsFree(marker.world) ? "" : " (NOT on a free cell)");
    report["markers"].push_back({{"colour", hex},
                                 {"pixel", {marker.pixel.x(), marker.pixel.y()}},
                                 {"world_m", {marker.world.x(), marker.world.y()}},
                                 {"residual_m", marker.residual_m ? nlohmann::json(*marker.residual_m) : nlohmann::json()},
                                 {"on_free_cell", trace.map.IsFree(marker.world)},
                                 {"radius_px", marker.radius_px},
                                 {"rim_pixels_not_free", marker.rim_pixels_not_free}});
  }
  if (trace.rms_residual_m) {
    std::printf("  fit residual: rms %.3f m, max %.3f m\n", *trace.rms_residual_m, *trace.max_residual_m);
  }
  report["checks"] = nlohmann::json::array();
  for (const Point2& point : checks) {
    const bool free = trace.map.IsFree(point);
    std::printf("  check (%.2f, %.2f): %s\n", point.x(), point.y(), free ? "free" : "NOT free");
    report["checks"].push_back({{"world_m", {point.x(), point.y()}}, {"on_free_cell", free}});
  }
  if (trace.free_components_after > trace.free_components_before) {
    std::printf("  warning: thickening the walls split the free space (%d -> %d components): a doorway closed\n",
                trace.free_components_before, trace.free_components_after);
  }
  SaveRosMap(trace.map, options.output_yaml);
  const MapDescription description = DescribeMap(trace.map);
  report["map"] = ToJson(description);
  std::printf("  map %.1f x %.1f m at %.3f m, free %.0f m^2 in %d components (largest %.0f m^2) -> %s\n",
              description.width_m, description.height_m, description.resolution_m, description.free_area_m2,
              description.free_components, description.largest_component_area_m2, options.output_yaml.c_str());
  if (!options.overlay_png.empty()) WritePngAtomically(DrawTraceOverlay(image, trace, checks), options.overlay_png);
  if (!options.report_json.empty()) WriteTextAtomically(options.report_json, report.dump(1) + "\n");
  return 0;
}

}  // namespace rendezvous
