// Who can talk to whom. The simulator alone knows the true poses and walls, so
// it decides the links (range plus line of sight on the true map, as in the
// paper) and the clusters they form; agents only ever learn the result, as the
// published link state.
#pragma once

#include <utility>
#include <vector>

#include "common/geometry.h"
#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

// Who links, and whether clusters last.
//  * kOurs: every pair within range_m (and sight); clusters are the connected
//    components of the links up now, so they split when robots part.
//  * kAuthors (scripts/cluster_controller.py): only cluster leaders (lowest
//    ids) are tested, the range of a leader whose cluster has n robots
//    growing to range_m * sqrt((2 n - 2 + pi) / pi) (a pair takes the larger);
//    links never break, so clusters never split; and followers leave the
//    world follower_vanish_s after joining (the authors delete their robots
//    5 s after they join). Line of sight is tested on the true map (theirs:
//    on the leader's own map).
enum class ClusterModel { kOurs, kAuthors };

struct LinkOptions {
  ClusterModel model = ClusterModel::kOurs;
  double follower_vanish_s = 5.0;  // kAuthors.
  // The paper's communication range d.
  double range_m = 2.7;
  // Walls block the radio as in the paper; off, only the range counts.
  bool require_line_of_sight = true;
  // A link that is up stays up through breaks of at most this long (a
  // follower's line of sight clipped by a door frame, a pair at the edge of
  // range): radio sessions outlive a lost packet or two, and every break and
  // relink would make the two sides re-elect and merge maps again. New links
  // still need range and sight. ClusterTracker applies it; 0 keeps only what
  // is in range and sight now.
  double hold_s = 2.0;
};

// Pairs (i, j), i < j, of robots that can talk: at most `range_m` apart and,
// if required, with a straight segment between them crossing only free cells
// of the true map. Sorted by i, then j.
std::vector<std::pair<int, int>> ComputeLinks(const GroundTruthMap& map,
                                              const std::vector<Point2>& positions,
                                              const LinkOptions& options);

// ClusterModel::kAuthors: pairs (i, j), i < j, of the leaders (first
// members) of `clusters` within the grown range of either, and in sight if
// required. Sorted by i, then j.
std::vector<std::pair<int, int>> ComputeLeaderLinks(const GroundTruthMap& map, const std::vector<Point2>& positions,
                                                    const std::vector<std::vector<int>>& clusters,
                                                    const LinkOptions& options);

// Connected components of the link graph over robots 0..robot_count-1: links
// relay, so robots talk multi-hop. Each cluster is sorted ascending and the
// clusters by their lowest id, so the same links always give the same result
// (leader election and logs rely on it). An unlinked robot is its own cluster.
// Every id in `links` must be in [0, robot_count).
std::vector<std::vector<int>> ComputeClusters(int robot_count,
                                              const std::vector<std::pair<int, int>>& links);

}  // namespace rendezvous
