// result.json (simulator/experiment/run_result.h): the end reason is typed, written and
// read back as its name, and an unknown one is an input error.
#include "simulator/experiment/run_result.h"

#include <doctest/doctest.h>

#include "common/input_error.h"

namespace rendezvous {
namespace {

TEST_CASE("run result: every end reason is written and read back by its name, and another name is an error") {
  for (const EndReason reason :
       {EndReason::kRendezvous, EndReason::kExplorationComplete, EndReason::kTimeLimit, EndReason::kRunning}) {
    CAPTURE(ToString(reason));
    CHECK(EndReasonFromString(ToString(reason), "result.json") == reason);
  }
  CHECK(std::string(ToString(EndReason::kExplorationComplete)) == "exploration_complete");
  CHECK_THROWS_WITH_AS(EndReasonFromString("earlier", "out/result.json"),
                       "out/result.json: end_reason 'earlier' is not rendezvous, exploration_complete, time_limit or "
                       "running",
                       InputError);
}

TEST_CASE("run result: result.json keeps what pictures read back") {
  RunOutcome outcome;
  outcome.end_reason = EndReason::kRendezvous;
  outcome.rendezvous_time_s = 412.5;
  outcome.cluster_times_s = {0.0, 412.5};
  outcome.final_leaders = {0, std::nullopt};
  outcome.sim_time_s = 412.5;
  RobotOutcome robot;
  robot.id = 1;
  robot.start = {1.0, 2.0, 0.5};
  robot.trajectory = {{0.0, {1.0, 2.0, 0.5}}, {10.0, {2.0, 2.0, 0.0}}};
  outcome.robots = {robot};
  const nlohmann::json json = ResultJson(ParseRunConfig({{"robots", 2}}, "test"), "map.yaml", outcome);
  CHECK(json.at("end_reason") == "rendezvous");
  CHECK(json.at("rendezvous") == true);
  const RunOutcome back = OutcomeFromResultJson(json, "result.json");
  CHECK(back.end_reason == EndReason::kRendezvous);
  CHECK(back.rendezvous_time_s == 412.5);
  CHECK(back.final_leaders == outcome.final_leaders);
  REQUIRE(back.robots.size() == 1u);
  CHECK(back.robots[0].trajectory.size() == 2u);
  nlohmann::json broken = json;
  broken["end_reason"] = "done";
  CHECK_THROWS_WITH_AS(OutcomeFromResultJson(broken, "r.json"), doctest::Contains("r.json: end_reason 'done'"),
                       InputError);
}

}  // namespace
}  // namespace rendezvous
