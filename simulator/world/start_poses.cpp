#include "simulator/world/start_poses.h"

#include <algorithm>
#include <cmath>

#include "common/input_error.h"
#include "simulator/world/lidar.h"
#include "simulator/world/map_description.h"
#include "simulator/world/robot_motion.h"
#include "common/text.h"

namespace rendezvous {
namespace {

std::string PoseText(const Pose2& pose) {
  char text[96];
  std::snprintf(text, sizeof(text), "[%g, %g, %g]", pose.x, pose.y, pose.theta);
  return text;
}

bool ApartFromAll(const GroundTruthMap& map, const Point2& position, const std::vector<Pose2>& placed,
                  const StartOptions& options) {
  return std::all_of(placed.begin(), placed.end(), [&](const Pose2& other) {
    return (other.position() - position).norm() >= options.min_separation_m &&
           !(options.out_of_sight && HasLineOfSight(map, position, other.position()));
  });
}

}  // namespace

std::vector<Pose2> ChooseStartPoses(const GroundTruthMap& map, int robot_count,
                                    const StartOptions& options, double robot_radius_m,
                                    std::mt19937_64& rng, const std::string& source) {
  int component_count = 0;
  const std::vector<int> labels = LabelFreeComponents(map, &component_count);
  const GridLimits& limits = map.limits();

  if (!options.poses.empty()) {
    const DiscFootprint robot(map, robot_radius_m);
    int first_label = -1;
    for (size_t i = 0; i < options.poses.size(); ++i) {
      const Pose2& pose = options.poses[i];
      const std::string key = source + ": key 'starts.poses[" + std::to_string(i) + "]': value " + PoseText(pose);
      const CellIndex cell = limits.CellOf(pose.position());
      if (!map.IsFree(cell) || !robot.FitsAt(pose.position())) {
        throw InputError(key + " is not free space for a robot of radius " + std::to_string(robot_radius_m) + " m");
      }
      const int label = labels[limits.Flat(cell)];
      if (i == 0) first_label = label;
      if (label != first_label) throw InputError(key + " is not connected to starts.poses[0]");
    }
    return options.poses;
  }

  std::vector<int> component_sizes(component_count, 0);
  for (const int label : labels) {
    if (label >= 0) ++component_sizes[label];
  }
  const int largest = static_cast<int>(
      std::max_element(component_sizes.begin(), component_sizes.end()) - component_sizes.begin());
  std::vector<int> candidates;
  for (int flat = 0; flat < static_cast<int>(labels.size()); ++flat) {
    if (component_count > 0 && labels[flat] == largest) candidates.push_back(flat);
  }
  if (candidates.empty()) throw InputError(source + ": map '" + map.name + "' has no free cells to start in");
  const DiscFootprint clearance(map, std::max(options.min_clearance_m, robot_radius_m));
  constexpr int kRestarts = 50, kTriesPerRobot = 2000;
  for (int restart = 0; restart < kRestarts; ++restart) {
    std::vector<Pose2> placed;
    for (int robot = 0; robot < robot_count; ++robot) {
      for (int attempt = 0; attempt < kTriesPerRobot; ++attempt) {
        const Point2 position = limits.CenterOf(limits.Unflat(candidates[rng() % candidates.size()]));
        if (!clearance.FitsAt(position) || !ApartFromAll(map, position, placed, options)) continue;
        const double heading = (static_cast<double>(rng() % 3600) / 3600.0) * 2.0 * M_PI - M_PI;
        placed.push_back({position.x(), position.y(), heading});
        break;
      }
      if (static_cast<int>(placed.size()) != robot + 1) break;
    }
    if (static_cast<int>(placed.size()) == robot_count) return placed;
  }
  throw InputError(source + ": key 'robots': value " + std::to_string(robot_count) +
                   ": cannot place that many robots " + FormatNumber(options.min_separation_m) +
                   " m apart" + (options.out_of_sight ? ", out of sight," : "") + " with " +
                   FormatNumber(options.min_clearance_m) + " m clearance in map '" + map.name + "'");
}

}  // namespace rendezvous
