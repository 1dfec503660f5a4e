// Batch runs (simulator/experiment/batch_run.h): deterministic per seed, and bad
// placements are input errors.
#include "simulator/experiment/batch_run.h"

#include <doctest/doctest.h>

#include <utility>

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

TEST_CASE("batch run: a team on several threads gives, field for field, the run on one") {
  const GroundTruthMap world = testing::LoopCorridor();
  // Lossy bus, uneven loop periods, and merges that take time or none (then
  // they run as the messages are taken, on the pool); a bus with no latency
  // takes messages one robot after another. Every order the threads could
  // change (random draws, messages, merges) is exercised.
  for (const auto& [merge_compute_s, bus_latency_s] : {std::pair{1.0, 0.02}, {0.0, 0.02}, {0.0, 0.0}}) {
    CAPTURE(merge_compute_s);
    CAPTURE(bus_latency_s);
    RunConfig config = ParseRunConfig({{"robots", 4},
                                       {"method", "fbr"},
                                       {"seed", 5},
                                       {"time_limit_s", 900},
                                       {"starts", {{"min_separation_m", 3.0}, {"out_of_sight", false}}},
                                       {"team",
                                        {{"bus_loss_probability", 0.2},
                                         {"bus_latency_s", bus_latency_s},
                                         {"agent_period_spread", 0.3},
                                         {"merge_compute_s", merge_compute_s}}}},
                                      "test");
    const auto result = [&](int threads) {
      BatchOptions options;
      options.threads = threads;
      nlohmann::json json = ResultJson(config, "inline", RunBatch(config, world, options));
      json.erase("wall_time_s");
      json.erase("real_time_factor");
      return json;
    };
    const nlohmann::json one = result(1);
    int merges = 0;
    for (const auto& robot : one["robot_results"]) merges += robot["merges"].get<int>();
    CHECK(merges > 0);  // The robots met and merged maps.
    CHECK(result(3) == one);
    CHECK(result(2) == one);
  }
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
