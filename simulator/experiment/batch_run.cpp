#include "simulator/experiment/batch_run.h"

#include <algorithm>
#include <chrono>

#include "common/input_error.h"
#include "simulator/experiment/episode.h"
#include "simulator/world/live_world.h"
#include "simulator/experiment/team.h"

namespace rendezvous {
namespace {

LayerSnapshot TakeLayers(double time_s, const RunConfig& config, const LiveWorld& world, Team& team) {
  LayerSnapshot layers;
  layers.time_s = time_s;
  layers.cell_m = config.exploration.mapping.resolution_m;
  layers.trace_radius_m = config.exploration.trace.footprint_radius_m;
  for (int id = 0; id < team.size(); ++id) {
    TeamAgent& agent = team.agent(id);
    if (agent.FollowedLeader()) continue;
    const Pose2& frame = world.start(id);
    const OccupancyMap& map = agent.explorer().map();
    ClusterLayer layer;
    layer.leader = id;
    for (const CellIndex& cell : map.FreeCells()) layer.known_free_cells.push_back(frame * map.CenterOf(cell));
    for (const Frontier& frontier : agent.RealFrontiers()) {
      for (const CellIndex& cell : frontier.cells) layer.frontier_cells.push_back(frame * map.CenterOf(cell));
    }
    if (const std::optional<ExplorationTrace>& trace = agent.explorer().trace()) {
      for (const Frontier& frontier : trace->virtual_frontiers()) {
        for (const CellIndex& cell : frontier.cells) layer.virtual_frontier_cells.push_back(frame * map.CenterOf(cell));
      }
      for (const TracePose& pose : trace->remembered_poses()) layer.trace_poses.push_back(frame * pose.position);
    }
    layers.clusters.push_back(std::move(layer));
  }
  return layers;
}

}  // namespace

RunOutcome RunBatch(const RunConfig& config, const GroundTruthMap& map, const BatchOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  TimingStats* const timing = options.timing;
  const ProgressCallback& progress = options.progress;
  const std::optional<double>& layers_at_s = options.layers_at_s;
  WorkerPool pool(config.robots > 1 ? options.threads : 1);
  // The world and the agents, as in a deployment, with the bus for DDS.
  Episode episode(config, map, CoverageSource::kAgentMaps, timing, options.analyses, &pool);
  LiveWorld& world = episode.world();
  RunRecording* const recording = options.recording;
  if (recording) recording->Begin(world);
  Team team(config, timing, [&](int robot, const OccupancyMap& map, const std::vector<CellClassChange>& changes) {
    episode.RecordAgentMap(robot, map, changes);
    if (recording && !changes.empty()) recording->OnMapChanged(robot);
  }, &pool);
  const int robots = config.robots;
  double next_progress_s = 0.0;

  EndReason end_reason = EndReason::kTimeLimit;
  std::optional<LayerSnapshot> layers;
  for (;;) {
    const double time_s = world.time_s();
    for (int id = 0; id < robots; ++id) episode.OnStatus(id, team.node(id).Status(time_s));
    {
      ScopedTimer timer(timing, "team");
      if (const std::optional<LinkState> links = episode.BeginStep()) team.OnLinkState(*links);
    }
    if (layers_at_s && !layers && time_s >= *layers_at_s - 1e-9) layers = TakeLayers(time_s, config, world, team);
    if (const std::optional<EndReason> reason = episode.Ended()) {
      end_reason = *reason;
      break;
    }
    if (recording) recording->OnStep(time_s, world, team);

    if (world.scan_due()) {
      std::vector<int> scanning;
      for (int id = 0; id < robots; ++id) {
        if (!world.Vanished(id)) scanning.push_back(id);
      }
      const std::vector<StampedScan> scans = episode.Scans(scanning, &pool);
      if (recording) recording->OnScans(scans);
      team.OnScans(scans);
    }
    std::vector<StampedPose> odometry;
    for (int id = 0; id < robots; ++id) odometry.push_back(world.Odometry(id));
    const std::vector<VelocityCommand>& commands = team.Step(time_s, odometry);
    if (progress && time_s >= next_progress_s - 1e-9) {
      progress(time_s, episode.coverage());
      next_progress_s += options.progress_period_s;
    }
    episode.EndStep(commands);
  }
  // A run that ended before the asked time shows its end.
  if (layers_at_s && !layers) layers = TakeLayers(world.time_s(), config, world, team);
  if (recording) {
    recording->OnStep(world.time_s(), world, team);
    recording->Close();
  }

  RunOutcome outcome = episode.Outcome(end_reason);
  outcome.layers = std::move(layers);
  for (int id = 0; id < robots; ++id) {  // As they are now, not as last reported.
    outcome.final_leaders[id] = team.agent(id).leader();
    outcome.robots[id].stats = team.agent(id).explorer().stats();
    outcome.robots[id].merges = team.agent(id).merges();
    outcome.robots[id].frame_corrections = team.agent(id).frame_corrections();
  }
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return outcome;
}

}  // namespace rendezvous
