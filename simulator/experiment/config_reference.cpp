#include "simulator/experiment/config_reference.h"

#include <map>
#include <stdexcept>

#include "simulator/experiment/run_config.h"

namespace rendezvous {
namespace {

// What each key means. Every key of the options table has an entry.
const std::map<std::string, std::string>& Meanings() {
  static const std::map<std::string, std::string> meanings = {
      {"description", "free text copied into `result.json`"},
      {"map", "a shipped map (`ring`, `office`, `intel`, `campus-1`, `campus-2`, `authors-ring`, `authors-office`, `authors-intel`, `authors-campus-1`, `authors-campus-2`) or the path of a ROS map YAML, relative to the config file (given with `--set`, to the working directory)"},
      {"robots", "team size; with more than one, robots meet, merge, elect a leader and follow it (docs/teams-and-deployment.md)"},
      {"method", "`fbe`: real frontiers only; `fbr`: real and virtual frontiers of the exploration trace"},
      {"seed", "everything random (starts, noise, loop phases) derives from it: same seed, same result"},
      {"time_limit_s", "simulated seconds before a run ends without rendezvous"},
      {"write_png", "also write `trajectories.png`"},
      {"simulation.step_s", "physics and control step, simulated seconds"},
      {"simulation.scan_rate_hz", "scans taken and integrated per simulated second"},
      {"simulation.coverage_period_s", "sampling period of `coverage_series`"},
      {"simulation.trajectory_period_s", "sampling period of each robot's `trajectory`"},
      {"robot.radius_m", "robot radius (TurtleBot3 burger)"},
      {"robot.max_speed_mps", "top linear speed"},
      {"robot.max_turn_rate_rps", "top turn rate"},
      {"robot.speed_noise_fraction", "actuation noise: standard deviation of actual over commanded speed"},
      {"robot.turn_noise_fraction", "actuation noise: standard deviation of actual over commanded turn rate"},
      {"lidar.range_m", "2D lidar range"},
      {"lidar.beam_count", "beams per scan, evenly spread over 360 degrees"},
      {"lidar.range_noise_stddev_m", "Gaussian noise on each return"},
      {"starts.min_separation_m", "random starts: at least this far apart"},
      {"starts.min_clearance_m", "random starts: at least this far from walls"},
      {"starts.out_of_sight", "random starts: no robot sees another"},
      {"starts.poses", "explicit world-frame starts `[[x, y, theta], ...]`, one per robot (empty: random)"},
      {"mapping.resolution_m", "robot map cell size"},
      {"exploration.alpha", "utility theta = alpha * length - (1 - alpha) * distance, both in metres: the paper's 1/4, and the authors' code's (`move_controller.py` `getCost`: 1.0 * length - 3.0 * distance)"},
      {"exploration.virtual_extra_distance_m", "FBR only, not in the paper: rank virtual frontiers as if this much farther (0: the paper's FBR; 10000: explore first, patrol once no real frontier is left)"},
      {"exploration.fbe_skips_traced_frontiers", "FBE only, an ablation (not Yamauchi's FBE): FBE keeps a trace too and skips the real frontiers whose centroid it covers, as FBR does, until only those are left"},
      {"exploration.min_frontier_length_m", "shorter frontiers are ignored (but see the next key)"},
      {"exploration.short_frontiers_before_finishing",
       "when no real frontier of `min_frontier_length_m` is left, take those down to `short_frontier_min_length_m`, "
       "and when those fail too plan through unknown space and try each frontier once more, before FBE finishes "
       "(FBR: before only virtual ones are left); not in the authors' code"},
      {"exploration.short_frontier_min_length_m", "the shortest frontier taken then"},
      {"exploration.frontier_length", "a frontier's length (real and virtual): `cells`, its cell count times resolution (explore_lite, the authors' code); `extent`, that capped by its cells' bounding-box diagonal"},
      {"exploration.distance", "distance to a frontier: `straight_line` to its nearest cell (the authors' code) or `path` (Dijkstra)"},
      {"exploration.plan_through_unknown", "`true`: unknown cells outside the robot radius of a seen obstacle are traversable at free cost and may be goals, as the authors' move_base costmap has it (inferred from ROS defaults); `false`: only the unseen gaps between beams, at twice the cost"},
      {"exploration.goal_handling", "`ours`: a frontier cell near the centroid, re-ranked every `reselect_period_s`, failures retried, recovery manoeuvres; `authors` (`move_controller.py`): the centroid, kept until reached or unreachable (banned for good), re-ranked only on a merge or after `stand_still_timeout_s` without moving; `stuck_for_good_s` without moving, or no frontier after one turn: stopped for good"},
      {"exploration.stand_still_timeout_s", "goal handling `authors`: re-rank after standing this long"},
      {"exploration.stuck_for_good_s", "goal handling `authors`: stopped for good after not moving this long"},
      {"exploration.goal_tolerance_m", "a goal is reached within this distance"},
      {"exploration.reselect_period_s", "goal handling `ours`: frontiers are re-ranked this often"},
      {"exploration.progress_timeout_s", "no progress toward a goal this long: blacklist it (`authors`: judged at re-ranks only)"},
      {"exploration.blacklist_radius_m", "a blacklisted goal bans frontiers within this radius"},
      {"exploration.safety_margin_m", "costmap: lethal inflation beyond the robot radius"},
      {"exploration.caution_radius_m", "costmap: cost-raising inflation beyond the robot radius"},
      {"exploration.lookahead_m", "path following: pure-pursuit lookahead"},
      {"exploration.stuck_timeout_s", "no motion this long: a recovery manoeuvre"},
      {"team.cluster_model", "`ours`: every pair in range links, clusters split; `authors` (`cluster_controller.py`): leaders only, range d * sqrt((2n - 2 + pi) / pi) for a cluster of n, links never break, followers leave the world `follower_vanish_s` after joining"},
      {"team.follower_vanish_s", "cluster model `authors`: a follower leaves the world this long after joining"},
      {"team.comm_range_m", "robots within this range (and line of sight) can talk"},
      {"team.line_of_sight", "links need line of sight on the true map"},
      {"team.link_period_s", "links are recomputed this often"},
      {"team.link_hold_s", "a link that is up survives breaks of at most this long; new links still need range and sight"},
      {"team.follow_distance_m", "followers keep this far behind the leader, times their rank"},
      {"team.wait_for_followers_m", "a leader stops (it may turn) while a follower is this much farther than its place in the line (0: never waits)"},
      {"team.max_wait_for_followers_s", "a leader waits for followers at most this long at a time"},
      {"team.regroup_timeout_s", "after a split, for at most this long: a follower heads for where its leader was last heard of, and the leader stops for the followers it lost"},
      {"team.relative_pose_noise_m", "noise of the relative position measured when robots meet"},
      {"team.relative_pose_noise_rad", "noise of the relative heading measured when robots meet"},
      {"team.frame_match_period_s", "a teammate's frame is corrected by matching its map at every merge, and a follower's scan this often (0: the meeting's measurement alone)"},
      {"team.bus_latency_s", "batch mode's in-process bus: latency of every message"},
      {"team.bus_loss_probability", "batch mode's in-process bus: loss of best-effort messages (election, poses, scans, status; map snapshots are reliable)"},
      {"team.heartbeat_period_s", "leader election: heartbeat period"},
      {"team.peer_timeout_s", "leader election: a silent peer is gone after this long"},
      {"team.agent_period_s", "each agent's control loop runs every `agent_period_s * (1 + agent_period_spread * u)`, u uniform in [-1, 1] per agent, from a random phase (at the first step at or after each due time)"},
      {"team.agent_period_spread", "spread of the agents' control periods (see `team.agent_period_s`)"},
      {"team.merge_compute_s", "batch mode: simulated seconds a map merge takes; meanwhile the robot coasts on its path and what it hears waits, as a deployment agent does while its map thread merges (0: instant)"},
      {"trace.pose_period_s", "FBR's exploration trace: a pose this often"},
      {"trace.footprint_radius_m", "FBR's exploration trace: each pose covers a disc of this radius"},
      {"trace.decay_time_s", "FBR's exploration trace: poses are forgotten after this long"},
      {"trace.poses_per_virtual_frontier", "every this many forgotten poses become virtual frontiers"},
      {"trace.min_virtual_frontier_length_m", "shorter virtual frontiers are dropped"},
      {"trace.virtual_frontier_geometry", "`ours`: the contour of the forgotten discs minus the trace, in known free space; `authors` (`blob_area.py`): the remaining trace's edge inside the last disc only, not masked by the map"},
  };
  return meanings;
}

std::string DefaultText(const nlohmann::json& value) {
  if (value.is_string()) return value.get<std::string>().empty() ? "\"\"" : "`" + value.get<std::string>() + "`";
  return value.dump();
}

}  // namespace

std::vector<std::string> KeysWithoutMeaning() {
  std::vector<std::string> missing;
  for (const ConfigKey& key : ConfigKeys()) {
    if (!Meanings().count(key.key)) missing.push_back(key.key);
  }
  return missing;
}

std::vector<std::string> MeaningsWithoutKey() {
  std::vector<std::string> extra;
  const std::vector<ConfigKey> keys = ConfigKeys();
  for (const auto& [name, meaning] : Meanings()) {
    bool found = false;
    for (const ConfigKey& key : keys) found |= key.key == name;
    if (!found) extra.push_back(name);
  }
  return extra;
}

std::string ConfigReferenceMarkdown() {
  for (const std::vector<std::string>& problem : {KeysWithoutMeaning(), MeaningsWithoutKey()}) {
    if (!problem.empty()) throw std::logic_error("config reference: no meaning or no key for '" + problem.front() + "'");
  }
  std::string table = "| key | default | accepts | meaning |\n|---|---|---|---|\n";
  for (const ConfigKey& key : ConfigKeys()) {
    table += "| `" + key.key + "` | " + DefaultText(key.default_value) + " | " + key.accepts + " | " +
             Meanings().at(key.key) + " |\n";
  }
  return table;
}

}  // namespace rendezvous
