// End-to-end tests of the multi-process deployment: the real `rendezvous
// launch`, simulator and agent processes over Cyclone DDS on loopback, with
// an independent DDS participant (tests/dds_probe.cpp) listening in or
// writing malformed samples. Each deployment gets its own partition prefix.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "deployment/deployment.h"
#include "deployment/process_group.h"
#include "tests/cli_runner.h"
#include "tests/temp_dir.h"

#ifndef RENDEZVOUS_DDS_PROBE
#error "RENDEZVOUS_DDS_PROBE must name the built dds_probe executable"
#endif

namespace rendezvous {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CliResult;
using testing::Contains;
using testing::ReadFile;
using testing::RunShell;
using testing::ShellQuote;
using testing::TempDir;

std::string Config(const std::string& name) { return std::string(RENDEZVOUS_SOURCE_DIR) + "/tests/data/" + name; }

std::string UniquePrefix(const std::string& name) { return "test-" + name + "-" + std::to_string(getpid()); }

std::string Launch(const std::string& config, const std::string& out, const std::string& prefix,
                   const std::string& extra = "", bool quiet = true) {
  return ShellQuote(RENDEZVOUS_BINARY) + " launch" + (quiet ? " --quiet" : "") + " --config " + ShellQuote(config) +
         " --out " + ShellQuote(out) + " --prefix " + ShellQuote(prefix) + " " + extra;
}

std::string Probe(const std::string& mode, const std::string& prefix, const std::string& options) {
  return ShellQuote(RENDEZVOUS_DDS_PROBE) + " " + mode + " --prefix " + ShellQuote(prefix) + " " + options;
}

// Runs `launch` (a Launch command line) with `dds_probe listen` beside it
// (`listen_options`), the probe's JSON line into `probe_json`: the launch's
// exit code and output, once both have ended.
CliResult LaunchBesideListener(const std::string& launch, const std::string& prefix, const std::string& listen_options,
                               const std::string& probe_json) {
  return RunShell("(" + Probe("listen", prefix, listen_options) + " > " + ShellQuote(probe_json) + ") & " + launch +
                  "; code=$?; wait; exit $code");
}

json ReadJson(const std::string& path) {
  const json parsed = json::parse(ReadFile(path), nullptr, false);
  REQUIRE_FALSE(parsed.is_discarded());
  return parsed;
}

void CheckProcessesOk(const json& result) {
  for (const json& process : result.at("deployment").at("processes")) {
    CAPTURE(process.dump());
    if (process.at("killed_by_launch").get<bool>()) continue;
    CHECK(process.at("exit_code").get<int>() == 0);
    CHECK(process.at("signal").get<int>() == 0);
  }
}

TEST_CASE("deployment: two agent processes meet over DDS and leave result.json and a PNG") {
  TempDir dir;
  const std::string out = dir.File("run");
  const std::string prefix = UniquePrefix("meet");
  // DDS Security, the default: no outside listener could hear it (the
  // listener cases below run plain DDS). Its credentials go with it.
  fs::create_directory(dir.File("tmp"));
  const CliResult run =
      RunShell("TMPDIR=" + ShellQuote(dir.File("tmp")) + " " + Launch(Config("dds_room.json"), out, prefix, "--rtf 20"));
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  const json result = ReadJson(out + "/result.json");
  // The room's only door is the only way out for both, so they meet on the
  // way to it: batch mode 5.0-6.5 s over seeds 1-30, this deployment 6-8 s.
  // (Two robots 6 m apart in a corridor, the scenario this test had before,
  // is a coin toss: in batch mode 1 of seeds 21-120 never met in 1500 s.)
  CHECK(result.at("rendezvous").get<bool>());
  CHECK(result.at("time_s").get<double>() <= 60.0);
  CHECK(result.at("cluster_times_s").at(1).get<double>() == result.at("time_s").get<double>());
  CHECK(result.at("deployment").at("transport") == "cyclonedds");
  CHECK(result.at("deployment").at("partition_prefix") == prefix);
  CHECK(result.at("deployment").at("requested_real_time_factor").get<double>() == 20.0);
  CHECK(result.at("deployment").at("processes").size() == 3);
  CheckProcessesOk(result);
  for (const json& agent : result.at("deployment").at("agents")) {
    CHECK(agent.at("bytes_sent").get<double>() > 0.0);
    // Steps come every 0.1 simulated s at best; the longest gap is at least that.
    CHECK(agent.at("control_gap_max_s").get<double>() >= 0.09);
    CHECK(agent.at("control_gap_max_s").get<double>() >= agent.at("control_gap_p99_s").get<double>());
    CHECK(agent.at("control_gap_p99_s").get<double>() > 0.0);
    // Each step's own time, at the simulator's pace: some; the longest bounds
    // the 99th percentile and the longest while a merge was under way.
    CHECK(agent.at("control_stall_max_s").get<double>() > 0.0);
    CHECK(agent.at("control_stall_max_s").get<double>() >= agent.at("control_stall_p99_s").get<double>());
    CHECK(agent.at("control_stall_max_s").get<double>() >= agent.at("control_stall_merging_max_s").get<double>());
    CHECK(agent.at("coasting_s").get<double>() >= 0.0);
  }
  CHECK(fs::file_size(out + "/trajectories.png") > 10000);
  CHECK(dir.Entries(dir.File("tmp")).empty());
}

TEST_CASE("deployment: in lockstep a run is batch mode's, to the last bit, until the first meeting") {
  TempDir dir;
  const std::string common = " --config " + ShellQuote(Config("dds_room.json")) +
                             " --set simulation.trajectory_period_s=0.1 --set write_png=false";
  const CliResult batch = RunShell(ShellQuote(RENDEZVOUS_BINARY) + " run --quiet" + common + " --out " +
                                   ShellQuote(dir.File("batch")));
  REQUIRE(batch.exit_code == 0);
  const CliResult lockstep = RunShell(ShellQuote(RENDEZVOUS_BINARY) + " launch --quiet --lockstep --rtf 1000" + common +
                                      " --prefix " + ShellQuote(UniquePrefix("lockstep")) + " --out " +
                                      ShellQuote(dir.File("dds")));
  INFO("stderr: " << lockstep.err);
  REQUIRE(lockstep.exit_code == 0);
  const json a = ReadJson(dir.File("batch") + "/result.json"), b = ReadJson(dir.File("dds") + "/result.json");
  CHECK(b.at("deployment").at("lockstep").get<bool>());
  const double first_meeting = a.at("cluster_events").at(0).at("time_s").get<double>();
  CHECK(b.at("cluster_events").at(0).at("time_s").get<double>() == first_meeting);
  for (int robot = 0; robot < 2; ++robot) {
    const json& ta = a.at("robot_results").at(robot).at("trajectory");
    const json& tb = b.at("robot_results").at(robot).at("trajectory");
    int compared = 0;
    for (size_t i = 0; i < ta.size() && i < tb.size() && ta[i][0].get<double>() <= first_meeting; ++i, ++compared) {
      CAPTURE(robot);
      CAPTURE(i);
      REQUIRE(ta[i] == tb[i]);  // Exactly: time, x, y, theta.
    }
    CHECK(compared > 20);
  }
}

TEST_CASE("deployment: after kill -9 of the leader the survivor re-elects itself and goes on") {
  TempDir dir;
  const std::string out = dir.File("run");
  const std::string prefix = UniquePrefix("crash");
  const CliResult run = LaunchBesideListener(Launch(Config("dds_three.json"), out, prefix, "--insecure --rtf 20 --kill 0@3"),
                                            prefix, "--robots 3 --seconds 10", dir.File("probe.json"));
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);  // A kill asked for is not a failure.
  const json result = ReadJson(out + "/result.json");
  CheckProcessesOk(result);
  const json& deployment = result.at("deployment");
  REQUIRE(deployment.at("lost_robots").size() == 1);
  const json& lost = deployment.at("lost_robots").at(0);
  CHECK(lost.at("robot") == 0);
  const double last_heard = lost.at("last_heard_time_s").get<double>();
  // Robot 1 followed robot 0 (lowest id) before the kill, and led itself
  // within a few heartbeat periods (0.5 s; peers time out after 2 s) after.
  bool followed_zero = false;
  std::optional<double> reelected;
  for (const json& event : deployment.at("leader_events")) {
    if (event.at("robot") != 1) continue;
    const double time = event.at("time_s").get<double>();
    if (event.at("leader") == 0 && time <= last_heard) followed_zero = true;
    if (event.at("leader") == 1 && time > last_heard && !reelected) reelected = time;
  }
  CHECK(followed_zero);
  REQUIRE(reelected.has_value());
  CHECK(*reelected - last_heard < 6.0);
  // Robot 1 merged robot 0's map at their meeting, and kept exploring.
  CHECK(deployment.at("agents").at(1).at("merges").get<int>() >= 1);
  const json& trajectory = result.at("robot_results").at(1).at("trajectory");
  double moved_after = 0.0;
  for (size_t index = 1; index < trajectory.size(); ++index) {
    if (trajectory[index].at(0).get<double>() < *reelected) continue;
    moved_after += std::hypot(trajectory[index].at(1).get<double>() - trajectory[index - 1].at(1).get<double>(),
                              trajectory[index].at(2).get<double>() - trajectory[index - 1].at(2).get<double>());
  }
  CHECK(moved_after > 5.0);
  const json probe = ReadJson(dir.File("probe.json"));
  CHECK(probe.at("violations").get<int>() == 0);
}

TEST_CASE("deployment: in the authors' cluster model the link state tells a follower it is out of the world") {
  // Robots 0 and 1 start linked: 1 follows 0 and leaves the world 5 s on
  // (team.follower_vanish_s); robot 2, far away, stays alone and in.
  TempDir dir;
  const std::string out = dir.File("run");
  const std::string prefix = UniquePrefix("vanish");
  const CliResult run = LaunchBesideListener(
      Launch(Config("dds_three.json"), out, prefix,
             "--insecure --rtf 20 --set team.cluster_model=authors --set time_limit_s=40"),
      prefix, "--robots 3 --seconds 10", dir.File("probe.json"));
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  const json result = ReadJson(out + "/result.json");
  CheckProcessesOk(result);
  const json probe = ReadJson(dir.File("probe.json"));
  CHECK(probe.at("violations").get<int>() == 0);
  CHECK(probe.at("out_of_world") == json::array({1}));
  // The world holds it: robot 1 moves no more after its first 6 s.
  const json& trajectory = result.at("robot_results").at(1).at("trajectory");
  std::optional<json> held;
  for (const json& sample : trajectory) {
    if (sample.at(0).get<double>() < 6.0) continue;
    if (!held) held = sample;
    CHECK(sample.at(1) == held->at(1));
    CHECK(sample.at(2) == held->at(2));
  }
  CHECK(held.has_value());
}

TEST_CASE("deployment: kill -9 of the launcher while its children start leaves no process behind") {
  // The children once bound themselves to the launcher only after loading
  // config, map and world: a kill in the first second left them running.
  TempDir dir;
  const std::string prefix = UniquePrefix("orphans");
  for (const std::string delay : {"0.05", "0.4", "1.5"}) {
    CAPTURE(delay);
    // Output to /dev/null: a process left behind would hold this shell's pipes open.
    // "[-]" keeps the pattern from matching this shell's own command line.
    const std::string pattern = ShellQuote("[-]-prefix " + prefix);
    const CliResult run = RunShell(Launch(Config("dds_three.json"), dir.File("run"), prefix) +
                                   " > /dev/null 2>&1 & launcher=$!; sleep " + delay +
                                   "; kill -9 $launcher; wait $launcher; sleep 1; pgrep -f -- " + pattern +
                                   " | wc -l; pkill -9 -f -- " + pattern + "; true");
    CHECK(run.out == "0\n");
  }
}

TEST_CASE("deployment: kill -9 of the simulator mid-run leaves no process behind") {
  // The launch fails, naming it, and stops the agents. (An agent killed
  // mid-run: the kill -9 cases above, through --kill, which counts from the
  // run's start. "[s]im", "[-]-prefix": patterns that do not match this
  // shell's own command line.)
  TempDir dir;
  const std::string prefix = UniquePrefix("kill-sim");
  const std::string pattern = ShellQuote("[-]-prefix " + prefix);
  const CliResult run = RunShell(
      Launch(Config("dds_three.json"), dir.File("run"), prefix, "--rtf 5 --set time_limit_s=200") + " > /dev/null 2> " +
      ShellQuote(dir.File("err")) + " & launcher=$!; sleep 4; pkill -9 -f -- " +
      ShellQuote("rendezvous [s]im.*[-]-prefix " + prefix) + "; wait $launcher; echo $?; sleep 1; pgrep -f -- " +
      pattern + " | wc -l; pkill -9 -f -- " + pattern + "; true");
  const std::string err = ReadFile(dir.File("err"));
  INFO("stderr: " << err);
  CHECK(run.out == "1\n0\n");
  CHECK(Contains(err, "launch: sim (pid"));
  CHECK(Contains(err, "was ended by signal 9"));
}

TEST_CASE("deployment: a launch stopped before its result keeps the earlier result.json") {
  TempDir dir;
  fs::create_directories(dir.File("run"));
  const std::string earlier = dir.Write("run/result.json", "{\"end_reason\": \"earlier\"}\n");
  const CliResult run = RunShell(Launch(Config("dds_three.json"), dir.File("run"), UniquePrefix("keep")) +
                                 " > /dev/null 2>&1 & launcher=$!; sleep 1.5; kill -INT $launcher; wait $launcher");
  CHECK(run.exit_code == 130);
  CHECK(ReadFile(earlier) == "{\"end_reason\": \"earlier\"}\n");
  CHECK(dir.Entries(dir.File("run")) == std::vector<std::string>{"result.json"});
}

TEST_CASE("deployment: a second deployment with a prefix in use is refused, and the first goes on") {
  // Two given the same --prefix once silently read each other's statuses.
  TempDir dir;
  const std::string prefix = UniquePrefix("twice");
  // The first runs in real time (its robots meet after about 10 s) to be still running when the second starts.
  // Plain DDS: with DDS Security each deployment has its own authority and
  // neither can see the other (the secured rogue case below).
  const CliResult run = RunShell("(" + Launch(Config("dds_room.json"), dir.File("a"), prefix, "--insecure --rtf 1") +
                                 " 2> /dev/null; echo $? > " + ShellQuote(dir.File("a.code")) + ") & sleep 4; " +
                                 Launch(Config("dds_room.json"), dir.File("b"), prefix, "--insecure --rtf 10") +
                                 "; code_b=$?; wait; exit $code_b");
  CHECK(run.exit_code != 0);
  CHECK(Contains(run.err, "--prefix: value '" + prefix + "' is in use by another deployment on domain 0"));
  CHECK(ReadFile(dir.File("a.code")) == "0\n");
  const json result = ReadJson(dir.File("a/result.json"));
  CHECK(result.at("deployment").at("lost_robots").empty());
}

TEST_CASE("deployment: two deployments on one domain do not hear each other") {
  TempDir dir;
  const std::string a = UniquePrefix("pair-a");
  const std::string b = UniquePrefix("pair-b");
  // Both run at once on domain 0; a listener on A's partitions must hear one
  // simulator (epochs in order) and no robot naming one it never met.
  const CliResult run = RunShell(
      "(" + Probe("listen", a, "--robots 2 --seconds 6") + " > " + ShellQuote(dir.File("probe.json")) + ") & " +
      "(" + Launch(Config("dds_room.json"), dir.File("a"), a, "--insecure --rtf 20") + " > /dev/null; echo $? > " +
      ShellQuote(dir.File("a.code")) + ") & " +
      Launch(Config("dds_room.json"), dir.File("b"), b, "--insecure --rtf 20 --set seed=2") +
      "; code_b=$?; wait; [ $code_b -eq 0 ] && [ \"$(cat " + ShellQuote(dir.File("a.code")) + ")\" = 0 ]");
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  for (const auto& [name, prefix] : {std::pair{"a", a}, std::pair{"b", b}}) {
    const json result = ReadJson(dir.File(std::string(name) + "/result.json"));
    CAPTURE(name);
    CHECK(result.at("deployment").at("partition_prefix") == prefix);
    CHECK(result.at("deployment").at("lost_robots").empty());
    CHECK(result.at("robot_results").size() == 2);
    CheckProcessesOk(result);
  }
  const json probe = ReadJson(dir.File("probe.json"));
  CHECK(probe.at("violations").get<int>() == 0);
  CHECK(probe.at("link_states").get<int>() > 0);
}

// A 3-robot deployment (launch options `launch_extra`) beside a rogue
// probe writing as robot 0 (`rogue_options`): it must end well, no robot lost.
std::pair<CliResult, json> RunBesideRogue(const TempDir& dir, const std::string& name, const std::string& rogue_options,
                                          const std::string& launch_extra) {
  const std::string out = dir.File("run");
  const std::string prefix = UniquePrefix(name);
  // A listener beside it, for what an outsider can read.
  const CliResult run = RunShell("(" + Probe("rogue", prefix, "--robot 0 " + rogue_options) + " > /dev/null) & (" +
                                 Probe("listen", prefix, "--robots 3 --seconds 6") + " > " +
                                 ShellQuote(dir.File("listener.json")) + " 2> /dev/null) & " +
                                 Launch(Config("dds_three.json"), out, prefix,
                                        launch_extra + " --rtf 20 --set time_limit_s=120") +
                                 "; code=$?; wait; exit $code");
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  json result = ReadJson(out + "/result.json");
  CheckProcessesOk(result);
  CHECK(result.at("deployment").at("lost_robots").empty());
  return {run, result};
}

TEST_CASE("deployment: with DDS Security (the default) a rogue participant on the host reaches nothing") {
  TempDir dir;
  // It writes from the start, a clock too: unauthenticated, the simulator's
  // check for a prefix in use does not see it either.
  const auto [run, result] = RunBesideRogue(dir, "secure", "--seconds 8 --wait-for-clock 0", "");
  INFO("stderr: " << run.err);
  CHECK(result.at("deployment").at("rejected_samples").empty());
  CHECK_FALSE(Contains(run.err, "dropped a"));
  for (const json& leader : result.at("final_leaders")) CHECK(leader.get<int>() < 3);
  CHECK(result.at("sim_time_s").get<double>() < 2e9);
  // Nor can it read anything: the listener heard no election, no link state.
  const json listener = ReadJson(dir.File("listener.json"));
  CHECK(listener.at("election_samples").get<int>() == 0);
  CHECK(listener.at("link_states").get<int>() == 0);
}

TEST_CASE("deployment: malformed samples from a rogue writer are dropped without a crash (plain DDS)") {
  TempDir dir;
  // The rogue waits for the run's clock (it writes a clock too, and the
  // simulator checks its prefix is free before it starts).
  const auto [run, result] = RunBesideRogue(dir, "rogue", "--seconds 4", "--insecure");
  INFO("stderr: " << run.err);
  CHECK(Contains(run.err, "dropped a robot_0/map sample"));
  // In plain DDS anyone can read: the listener heard the run.
  CHECK(ReadJson(dir.File("listener.json")).at("link_states").get<int>() > 0);
  CHECK(Contains(run.err, "dropped a robot_0/election sample"));
  CHECK(Contains(run.err, "dropped a link_state sample"));
  CHECK(Contains(run.err, "sim: dropped a robot_0/status sample"));
  // Well-formed but impossible: a clock and odometry at 2e9 s (a forged
  // clock once had an agent declared lost), a leader outside the team.
  CHECK(Contains(run.err, "dropped a clock sample: clock 2e+09 s is outside the run"));
  CHECK(Contains(run.err, "dropped a robot_0/odom sample: odometry time_s 2e+09 s is outside the run"));
  CHECK(Contains(run.err, "leader 777 is not a robot of the team"));
  CHECK(Contains(run.err, "8192 x 8192 is more than this building's maps can span"));
  for (const json& leader : result.at("final_leaders")) CHECK(leader.get<int>() < 3);
  // Counted in result.json, and at most five lines per topic and process
  // (plus one per 10 s): the rogue sends thousands.
  CHECK(result.at("deployment").at("rejected_samples").at("robot_0/status").get<int>() >= 1);
  for (const std::string topic : {"robot_0/map", "robot_0/election", "link_state", "robot_0/status"}) {
    CAPTURE(topic);
    size_t lines = 0;
    for (size_t at = run.err.find("dropped a " + topic + " sample"); at != std::string::npos;
         at = run.err.find("dropped a " + topic + " sample", at + 1)) {
      ++lines;
    }
    CHECK(lines <= 5u * 4u);  // Three agents and the simulator.
  }
}

TEST_CASE("deployment: an agent is lost when silent in wall time and, free-running, at the requested pace") {
  SimOptions options;
  options.agent_timeout_s = 3.0;
  options.real_time_factor = 50.0;
  CHECK_FALSE(AgentLost(2.9, 145.0, options));
  CHECK(AgentLost(3.1, 151.0, options));
  // A simulator held back itself (a team's start on 2 cores): 3.1 wall s
  // brought 1.4 simulated s, not the 150 s asked for.
  CHECK_FALSE(AgentLost(3.1, 1.4, options));
  CHECK(AgentLost(30.0, 151.0, options));
  options.lockstep = true;  // The world waits for its agents: wall time alone.
  CHECK(AgentLost(3.1, 0.1, options));
  CHECK_FALSE(AgentLost(2.9, 0.1, options));
}

TEST_CASE("deployment: the join timeout is 15 s up to 16 agents, grows with the pairs, and stops at Cyclone's 100 s") {
  CHECK(JoinTimeout_s(2) == 15.0);
  CHECK(JoinTimeout_s(16) == 15.0);
  CHECK(JoinTimeout_s(32) == doctest::Approx(15.0 * 32 * 33 / (16 * 17)));
  CHECK(JoinTimeout_s(40) > JoinTimeout_s(32));
  CHECK(JoinTimeout_s(64) == 100.0);
  // The simulator waits for every agent's restarts.
  CHECK(StartupTimeout_s(3) == 120.0);
  CHECK(StartupTimeout_s(40) >= (kJoinRestarts + 1) * JoinTimeout_s(40));
}

TEST_CASE("deployment: a wave starts once DDS has joined every agent before it, or after the timeout") {
  StartWaves waves(5, 2, 10.0);
  const StartWaves::Wave first = waves.Due(0.0);
  CHECK(first.first == 0);
  CHECK(first.end == 2);
  CHECK(waves.Due(1.0).end == 2);  // Nothing due: nobody has said it is joined.
  waves.Joined(1);
  CHECK(waves.Due(2.0).end == 2);  // Agent 0 has not.
  waves.Joined(0);
  const StartWaves::Wave second = waves.Due(3.0);
  CHECK(second.first == 2);
  CHECK(second.end == 4);
  CHECK(second.all_joined);
  CHECK(second.waited_s == 3.0);
  // Agent 0 was started again: its new participant has to be joined anew.
  waves.Joined(2);
  waves.Joined(3);
  waves.Restarted(0);
  CHECK(waves.Due(4.0).end == 4);
  // Without word from it, the last wave (one agent) starts after the timeout.
  CHECK(waves.Due(13.0).end == 4);
  const StartWaves::Wave last = waves.Due(13.5);
  CHECK(last.first == 4);
  CHECK(last.end == 5);
  CHECK_FALSE(last.all_joined);
  CHECK(last.waited_s == 10.5);
  CHECK(waves.started() == 5);
  CHECK(waves.Due(100.0).end == 5);  // Every agent is started.
  CHECK(waves.Due(100.0).first == 5);
}

TEST_CASE("deployment: with waves of one agent each starts once DDS has joined the ones before it") {
  TempDir dir;
  const std::string out = dir.File("run");
  const std::string prefix = UniquePrefix("waves");
  // Not --quiet: the launcher says when each wave starts.
  const CliResult run = RunShell(Launch(Config("dds_three.json"), out, prefix,
                                        "--rtf 20 --set time_limit_s=5 --set write_png=false --start-wave 1",
                                        /*quiet=*/false));
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(Contains(run.err, "launch: simulator and 1 agent started"));
  CHECK(Contains(run.err, "the other 2 in waves of 1 as DDS joins them"));
  CHECK(Contains(run.err, "launch: agents 1 to 1 started (DDS had joined the 1 before them in "));
  CHECK(Contains(run.err, "launch: agents 2 to 2 started (DDS had joined the 2 before them in "));
  CheckProcessesOk(ReadJson(out + "/result.json"));
}

TEST_CASE("deployment: an agent DDS joins to no one exits with code 75, naming whom it does not hear, at its nice level") {
  // Alone on its prefix: no simulator, no teammate (plain DDS); 3 nice
  // levels below the shell that started it, as the launcher asks for 5.
  const CliResult alone = RunShell(ShellQuote(RENDEZVOUS_BINARY) + " agent --config " + ShellQuote(Config("dds_room.json")) +
                                   " --id 0 --join-timeout 1 --nice 3 --prefix " + ShellQuote(UniquePrefix("alone")) +
                                   " & pid=$!; sleep 0.5; echo nice $(($(ps -o ni= -p $pid) - $(ps -o ni= -p $$))); " +
                                   "wait $pid");
  CHECK(alone.exit_code == kExitNotJoined);
  CHECK(Contains(alone.err, "agent 0: DDS joined it to no one in 1 s and not yet to the simulator, agent 1"));
  CHECK(Contains(alone.out, "nice 3"));
}

TEST_CASE("deployment: an agent that DDS cannot join to a frozen teammate is started again and hears it") {
  TempDir dir;
  const std::string out = dir.File("run");
  const std::string prefix = UniquePrefix("frozen");
  // Agent 1 is stopped as it starts, for longer than agent 0 waits for DDS
  // to join it to anyone more (15 s): agent 0 exits with code 75 and the
  // launcher starts it again; once agent 1 goes on, the run starts. The two
  // start linked (robot 2 far away): they merge maps and agree on a leader.
  const std::string agent_1 = "'agent --id 1 .* --prefix " + prefix + "( |$)'";
  const CliResult run = RunShell(Launch(Config("dds_three.json"), out, prefix, "--rtf 20 --set time_limit_s=60") +
                                 " & launch=$!; " +
                                 "until pid=$(pgrep -f " + agent_1 + "); do sleep 0.005; done; kill -STOP $pid; " +
                                 "sleep 17; kill -CONT $pid; wait $launch");
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(Contains(run.err, "agent 0: DDS joined it to no one in 15 s and not yet to "));
  CHECK(Contains(run.err, "agent 1; exiting to be started again"));
  CHECK(Contains(run.err, "launch: starting agent 0 again (1 of 2)"));
  const json result = ReadJson(out + "/result.json");
  CheckProcessesOk(result);  // Exit code 0 at the end, after its restart.
  CHECK(result.at("deployment").at("processes").at(1).at("restarts") == 1);
  const json& deployment = result.at("deployment");
  CHECK(deployment.at("agents").at(0).at("merges").get<int>() >= 1);
  CHECK(deployment.at("agents").at(1).at("merges").get<int>() >= 1);
  bool one_follows_zero = false;
  for (const json& event : deployment.at("leader_events")) one_follows_zero |= event.at("robot") == 1 && event.at("leader") == 0;
  CHECK(one_follows_zero);
}

TEST_CASE("deployment: before a run the launcher starts again a child that ended with the restart code, twice at most") {
  TempDir dir;
  const std::string count = dir.File("starts");
  ProcessGroup children;
  children.Start("steady", {"/bin/sh", "-c", "sleep 30"});
  children.Start("unjoined", {"/bin/sh", "-c", "echo x >> " + ShellQuote(count) + "; exit 75"});
  int restarted = 0;
  bool going = true;
  for (int attempt = 0; attempt < 500 && going; ++attempt) {
    usleep(10000);
    children.Reap();
    going = children.RestartEndedWith(75, 2, "test");
    restarted = children.children()[1].restarts;
  }
  CHECK_FALSE(going);  // Its third end is its last.
  CHECK(restarted == 2);
  CHECK(ReadFile(count) == "x\nx\nx\n");
  CHECK(children.children()[0].running);
  nlohmann::json fates;
  CHECK_FALSE(children.Fates(&fates));
  CHECK(fates[1].at("restarts") == 2);
  CHECK(fates[1].at("exit_code") == 75);
  children.ShutDown();
  CHECK_FALSE(children.AnyRunning());

  // Any other end before the run stops it at once.
  ProcessGroup other;
  other.Start("failed", {"/bin/sh", "-c", "exit 3"});
  bool fine = true;
  for (int attempt = 0; attempt < 500 && fine; ++attempt) {
    usleep(10000);
    other.Reap();
    fine = other.RestartEndedWith(75, 2, "test");
  }
  CHECK_FALSE(fine);
  CHECK(other.children()[0].restarts == 0);
}

TEST_CASE("deployment: bad input gives one error line and a non-zero exit") {
  TempDir dir;
  const CliResult missing = testing::RunCli({"launch", "--config", dir.File("none.json"), "--out", dir.File("x")});
  testing::CheckInputError(missing, {"none.json"});
  CHECK_FALSE(fs::exists(dir.File("x")));
  testing::CheckInputError(
      testing::RunCli({"launch", "--config", Config("dds_room.json"), "--out", dir.File("x"), "--kill", "5@1"}),
      {"--kill", "5@1"});
  testing::CheckInputError(testing::RunCli({"agent", "--config", Config("dds_room.json"), "--id", "9"}),
                           {"--id", "9"});
  // More agents than the loopback config gives a host participants for.
  testing::CheckInputError(testing::RunCli({"launch", "--config", Config("dds_room.json"), "--out", dir.File("x"),
                                            "--set", "robots=48", "--set", "starts.poses=[]"}),
                           {"dds_room.json", "'robots'", "48", "49 DDS participants", "MaxAutoParticipantIndex"});
  CHECK_FALSE(fs::exists(dir.File("x")));
  testing::CheckInputError(
      testing::RunCli({"sim", "--config", Config("dds_room.json"), "--out", dir.File("y"), "--rtf", "0"}),
      {"--rtf"});
  // A bad domain or prefix is refused before --out is touched: an earlier
  // result.json there once got deleted first.
  fs::create_directories(dir.File("earlier"));
  const std::string earlier = dir.Write("earlier/result.json", "{\"end_reason\": \"rendezvous\"}\n");
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--domain", "233"},
                                              std::vector<std::string>{"--prefix", "rdv*"}}) {
    std::vector<std::string> arguments = {"launch", "--config", Config("dds_room.json"), "--out", dir.File("earlier")};
    arguments.insert(arguments.end(), bad.begin(), bad.end());
    testing::CheckInputError(testing::RunCli(arguments), {bad.front(), bad.back()});
    CHECK(testing::ReadFile(earlier) == "{\"end_reason\": \"rendezvous\"}\n");
  }
  // Never DDS off loopback: a foreign Cyclone config is refused.
  const CliResult foreign = RunShell("CYCLONEDDS_URI=file:///etc/other.xml " + ShellQuote(RENDEZVOUS_BINARY) +
                                     " agent --config " + ShellQuote(Config("dds_room.json")) + " --id 0");
  CHECK(foreign.exit_code == 1);
  CHECK(Contains(foreign.err, "loopback"));
}

}  // namespace
}  // namespace rendezvous
