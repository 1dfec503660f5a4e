// Campaign statistics: means with Student t intervals, Wilson intervals for
// success rates, and the paired bootstrap.
#include <doctest/doctest.h>

#include "simulator/experiment/statistics.h"

namespace rendezvous {
namespace {

TEST_CASE("statistics: mean, sample stddev and a Student t interval") {
  const SampleSummary summary = Summarize({1.0, 2.0, 3.0, 4.0});
  CHECK(summary.count == 4);
  REQUIRE(summary.mean);
  REQUIRE(summary.stddev);
  REQUIRE(summary.mean_ci95);
  CHECK(*summary.mean == doctest::Approx(2.5));
  CHECK(*summary.stddev == doctest::Approx(1.290994));
  const double half = 3.182 * 1.290994 / 2.0;
  CHECK(summary.mean_ci95->low == doctest::Approx(2.5 - half));
  CHECK(summary.mean_ci95->high == doctest::Approx(2.5 + half));
}

TEST_CASE("statistics: no samples give no mean, one sample no spread") {
  CHECK_FALSE(Summarize({}).mean);
  const SampleSummary one = Summarize({7.0});
  REQUIRE(one.mean);
  CHECK(*one.mean == 7.0);
  CHECK_FALSE(one.stddev);
  CHECK_FALSE(one.mean_ci95);
}

TEST_CASE("statistics: Student t quantiles from the table and beyond it") {
  CHECK(StudentT975(1) == doctest::Approx(12.706));
  CHECK(StudentT975(9) == doctest::Approx(2.262));
  CHECK(StudentT975(30) == doctest::Approx(2.042));
  CHECK(StudentT975(60) == doctest::Approx(2.000).epsilon(0.002));
  CHECK(StudentT975(100000) == doctest::Approx(1.960).epsilon(0.001));
}

TEST_CASE("statistics: Wilson intervals stay inside [0, 1] and are not degenerate at 0 or n successes") {
  const Interval all = WilsonInterval95(10, 10);
  CHECK(all.high == doctest::Approx(1.0));
  CHECK(all.low == doctest::Approx(0.7225).epsilon(0.001));
  const Interval none = WilsonInterval95(0, 10);
  CHECK(none.low == doctest::Approx(0.0));
  CHECK(none.high == doctest::Approx(0.2775).epsilon(0.001));
  const Interval half = WilsonInterval95(5, 10);
  CHECK(half.low == doctest::Approx(1.0 - half.high));
}

TEST_CASE("statistics: the bootstrap is deterministic, brackets the statistic, and gives up when undefined") {
  const std::vector<double> values = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const auto mean = [&values](const std::vector<int>& indices) -> std::optional<double> {
    double sum = 0.0;
    for (const int index : indices) sum += values[index];
    return sum / indices.size();
  };
  const std::optional<Interval> first = BootstrapInterval95(10, mean);
  const std::optional<Interval> second = BootstrapInterval95(10, mean);
  REQUIRE(first);
  REQUIRE(second);
  CHECK(first->low == second->low);
  CHECK(first->high == second->high);
  CHECK(first->low < 5.5);
  CHECK(first->high > 5.5);
  CHECK(first->low > 3.0);
  CHECK(first->high < 8.0);
  const auto constant = [](const std::vector<int>&) -> std::optional<double> { return 2.0; };
  const std::optional<Interval> fixed = BootstrapInterval95(5, constant);
  REQUIRE(fixed);
  CHECK(fixed->low == 2.0);
  CHECK(fixed->high == 2.0);
  const auto never = [](const std::vector<int>&) -> std::optional<double> { return std::nullopt; };
  CHECK_FALSE(BootstrapInterval95(5, never));
  CHECK_FALSE(BootstrapInterval95(1, constant));
}

}  // namespace
}  // namespace rendezvous
