// How a team is configured (the `team.*` keys of a run config): the radio
// model, following, the relative-pose measurement, the in-process bus, the
// election's timing and each agent's loop.
#pragma once

#include "agent/leader_election.h"
#include "simulator/world/communication_links.h"
#include "simulator/experiment/message_bus.h"

namespace rendezvous {

struct TeamOptions {
  LinkOptions links;
  double link_period_s = 0.5;           // How often the simulator recomputes links.
  double follow_distance_m = 1.0;       // Chain spacing behind the leader, per follower.
  double wait_for_followers_m = 1.2;    // A leader stops while a follower lags this much more...
  double max_wait_for_followers_s = 10.0;  // ...for at most this long at a time (0 m: never waits).
  double regroup_timeout_s = 30.0;      // After a split, lost followers and their leader seek each other this long.
  double relative_pose_noise_m = 0.05;  // Stddev of the meeting measurement, per axis...
  double relative_pose_noise_rad = 0.02;  // ...and of its heading.
  double frame_match_period_s = 5.0;    // Frames corrected by map matching, per follower this often (0: never).
  BusOptions bus;
  LeaderElectionOptions election;
  // Batch mode: each agent's control loop has its own period,
  // agent_period_s * (1 + agent_period_spread * u) with u uniform in [-1, 1],
  // and its own phase, uniform in [0, period); it runs at the first
  // simulation step at or after each due time (so periods shorter than the
  // step run every step). The deployment's agents run in their own processes.
  double agent_period_s = 0.1;
  double agent_period_spread = 0.0;
  // Batch mode: simulated seconds a map merge takes to compute. Meanwhile
  // the robot coasts on the path it was driving and what it hears waits
  // (agent/agent_node.h), as a deployment agent does while its merge thread
  // works; 0: merges are instant.
  double merge_compute_s = 0.0;
};

}  // namespace rendezvous
