#include "simulator/world/communication_links.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

#include "simulator/world/lidar.h"

namespace rendezvous {

std::vector<std::pair<int, int>> ComputeLinks(const GroundTruthMap& map,
                                              const std::vector<Point2>& positions,
                                              const LinkOptions& options) {
  std::vector<std::pair<int, int>> links;
  const int count = static_cast<int>(positions.size());
  const double range_squared = options.range_m * options.range_m;
  for (int i = 0; i < count; ++i) {
    for (int j = i + 1; j < count; ++j) {
      // The cheap range test first: most pairs are far apart, and a ray cast
      // costs a cell walk.
      if ((positions[j] - positions[i]).squaredNorm() > range_squared) continue;
      if (options.require_line_of_sight && !HasLineOfSight(map, positions[i], positions[j])) {
        continue;
      }
      links.emplace_back(i, j);
    }
  }
  return links;
}

std::vector<std::pair<int, int>> ComputeLeaderLinks(const GroundTruthMap& map, const std::vector<Point2>& positions,
                                                    const std::vector<std::vector<int>>& clusters,
                                                    const LinkOptions& options) {
  const auto range = [&options](size_t size) {
    return options.range_m * std::sqrt((2.0 * static_cast<double>(size) - 2.0 + M_PI) / M_PI);
  };
  std::vector<std::pair<int, int>> links;
  for (size_t a = 0; a < clusters.size(); ++a) {
    for (size_t b = a + 1; b < clusters.size(); ++b) {
      const int i = std::min(clusters[a].front(), clusters[b].front());
      const int j = std::max(clusters[a].front(), clusters[b].front());
      const double reach = std::max(range(clusters[a].size()), range(clusters[b].size()));
      if ((positions[j] - positions[i]).squaredNorm() > reach * reach) continue;
      if (options.require_line_of_sight && !HasLineOfSight(map, positions[i], positions[j])) continue;
      links.emplace_back(i, j);
    }
  }
  std::sort(links.begin(), links.end());
  return links;
}

std::vector<std::vector<int>> ComputeClusters(int robot_count,
                                              const std::vector<std::pair<int, int>>& links) {
  // Union-find whose root is always the lowest id of its set, so the result
  // does not depend on the order of the links.
  std::vector<int> parent(static_cast<size_t>(std::max(robot_count, 0)));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](int robot) {
    while (parent[robot] != robot) robot = parent[robot] = parent[parent[robot]];
    return robot;
  };
  for (const auto& [a, b] : links) {
    assert(a >= 0 && b >= 0 && a < robot_count && b < robot_count);
    const int root_a = find(a), root_b = find(b);
    if (root_a < root_b) parent[root_b] = root_a;
    if (root_b < root_a) parent[root_a] = root_b;
  }
  // Visiting robots in ascending order appends each member in order and meets
  // each cluster first at its lowest id, its root.
  std::vector<std::vector<int>> clusters;
  std::vector<int> cluster_of_root(parent.size(), -1);
  for (int robot = 0; robot < robot_count; ++robot) {
    const int root = find(robot);
    if (cluster_of_root[root] < 0) {
      cluster_of_root[root] = static_cast<int>(clusters.size());
      clusters.emplace_back();
    }
    clusters[cluster_of_root[root]].push_back(robot);
  }
  return clusters;
}

}  // namespace rendezvous
