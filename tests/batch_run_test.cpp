// Batch runs (simulator/experiment/batch_run.h): deterministic per seed, and bad
// placements are input errors.
#include "simulator/experiment/batch_run.h"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "simulator/experiment/run_config.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

TEST_CASE("batch run: the same seed gives the identical result, another seed another start") {
  const GroundTruthMap world = testing::SmallBuilding();
  const auto without_wall_time = [](nlohmann::json result) {
    result.erase("wall_time_s");
    result.erase("real_time_factor");
    return result;
  };
  const RunConfig config = testing::OneRobot(7);
  const nlohmann::json first = without_wall_time(ResultJson(config, "inline", RunBatch(config, world)));
  const nlohmann::json second = without_wall_time(ResultJson(config, "inline", RunBatch(config, world)));
  CHECK(first == second);
  const nlohmann::json other = without_wall_time(ResultJson(testing::OneRobot(8), "inline", RunBatch(testing::OneRobot(8), world)));
  CHECK(other["robot_results"][0]["start_pose"] != first["robot_results"][0]["start_pose"]);
}

TEST_CASE("batch run: robots that cannot be placed are an input error naming the key") {
  const GroundTruthMap world = testing::SmallBuilding();
  RunConfig config = testing::OneRobot(1);
  config.robots = 6;
  config.starts.min_separation_m = 20.0;
  CHECK_THROWS_WITH_AS(RunBatch(config, world), doctest::Contains("key 'robots'"), InputError);
}

}  // namespace
}  // namespace rendezvous
