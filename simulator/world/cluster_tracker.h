// The simulator's view of who can talk: links and clusters over time, the
// meetings that join clusters, cluster events and t_i. The simulated world
// (simulator/world/live_world.h) keeps one.
#pragma once

#include <map>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/geometry.h"
#include "simulator/world/communication_links.h"
#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

enum class ClusterEventKind { kMerge, kSplit };
// "merge", "split", as result.json writes them.
const char* ToString(ClusterEventKind kind);
// Throws InputError naming `source` for any other text.
ClusterEventKind ClusterEventKindFromString(const std::string& text, const std::string& source);

struct ClusterEvent {
  double time_s;
  ClusterEventKind kind;
  std::vector<std::vector<int>> clusters;  // After the event.
};

struct ClusterUpdate {
  // In range and sight now, or up until at most LinkOptions::hold_s ago.
  std::vector<std::pair<int, int>> links;
  // (a, b): the first link joining two clusters of before this update (a
  // union-find over the old clusters keeps later links between them from
  // counting twice).
  std::vector<std::pair<int, int>> meetings;
  std::vector<std::vector<int>> previous_clusters;
};

class ClusterTracker {
 public:
  ClusterTracker(int robot_count, const LinkOptions& options);

  // Recomputes links and clusters at `time_s`, which must not go back. Robots
  // with present[i] false (e.g. a crashed agent's) have no links, held or
  // not; empty `present` means all are.
  ClusterUpdate Update(double time_s, const GroundTruthMap& map, const std::vector<Point2>& positions,
                       const std::vector<bool>& present = {});

  const std::vector<std::vector<int>>& clusters() const { return clusters_; }
  // The lowest id of each robot's cluster.
  const std::vector<int>& cluster_of() const { return cluster_of_; }
  const std::vector<int>& ClusterOf(int robot) const;
  int largest_cluster_size() const;
  // t_i: the first time the largest cluster had i + 1 robots (nullopt: never).
  const std::vector<std::optional<double>>& cluster_times_s() const { return cluster_times_s_; }
  const std::vector<ClusterEvent>& events() const { return events_; }

 private:
  const LinkOptions options_;
  std::map<std::pair<int, int>, double> link_up_s_;  // Links in the last update: when last in range and sight.
  std::vector<std::vector<int>> clusters_;
  std::vector<int> cluster_of_;
  std::vector<std::optional<double>> cluster_times_s_;
  std::vector<ClusterEvent> events_;
};

// What robot b's body looks like from robot a's (both given in the world),
// measured with Gaussian noise of the given standard deviations per axis and
// in heading: the relative-pose measurement two robots take when they meet.
Pose2 MeasureRelativePose(const Pose2& a_world, const Pose2& b_world, double noise_m, double noise_rad,
                          std::mt19937_64& rng);

}  // namespace rendezvous
