#include "visualizer/trajectory_sketch.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/atomic_file.h"

namespace rendezvous {
namespace {

// Distinct colours (BGR), one per robot, cycling.
const cv::Scalar kRobotColours[] = {{40, 40, 220},  {200, 110, 20}, {30, 160, 30},  {160, 40, 160},
                                    {0, 140, 255},  {140, 140, 0},  {90, 60, 140},  {60, 120, 200}};

}  // namespace

void WriteTrajectorySketch(const GroundTruthMap& map, const RunOutcome& outcome,
                           const std::string& png_path) {
  const GridLimits& limits = map.limits();
  // Upscale small maps so lines stay legible; image row 0 is the map's top.
  const int scale = std::max(1, 1200 / std::max(limits.width, limits.height));
  cv::Mat image(limits.height * scale, limits.width * scale, CV_8UC3);
  for (int y = 0; y < limits.height; ++y) {
    for (int x = 0; x < limits.width; ++x) {
      const TerrainCell cell = map.cells.at(x, y);
      const cv::Vec3b colour = cell == TerrainCell::kFree       ? cv::Vec3b(255, 255, 255)
                               : cell == TerrainCell::kOccupied ? cv::Vec3b(60, 60, 60)
                                                                : cv::Vec3b(200, 200, 200);
      image(cv::Rect(x * scale, (limits.height - 1 - y) * scale, scale, scale)).setTo(colour);
    }
  }
  const auto pixel = [&](const Point2& point) {
    const Point2 cells = (point - limits.origin) / limits.resolution;
    return cv::Point(static_cast<int>(cells.x() * scale), static_cast<int>((limits.height - cells.y()) * scale));
  };
  const int thickness = std::max(1, scale);
  for (const RobotOutcome& robot : outcome.robots) {
    const cv::Scalar colour = kRobotColours[robot.id % std::size(kRobotColours)];
    for (size_t i = 1; i < robot.trajectory.size(); ++i) {
      cv::line(image, pixel(robot.trajectory[i - 1].pose.position()), pixel(robot.trajectory[i].pose.position()),
               colour, thickness, cv::LINE_AA);
    }
    cv::circle(image, pixel(robot.start.position()), 6 * thickness, colour, thickness + 1, cv::LINE_AA);
  }
  WriteAtomically(png_path, [&image](const std::string& temporary) {
    return cv::imwrite(temporary, image, {cv::IMWRITE_PNG_COMPRESSION, 3}) ||
           (std::remove(temporary.c_str()), false);
  });
}

}  // namespace rendezvous
