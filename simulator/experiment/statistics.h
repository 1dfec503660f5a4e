// Summary statistics for campaign tables: means with Student-t intervals,
// proportions with Wilson intervals, and a paired percentile bootstrap for
// statistics (such as a ratio of means) that have no closed-form interval.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace rendezvous {

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

struct SampleSummary {
  int count = 0;
  std::optional<double> mean;    // Empty without samples.
  std::optional<double> stddev;  // Sample standard deviation (n - 1); empty below 2 samples.
  std::optional<Interval> mean_ci95;  // Student t; empty below 2 samples.
};

SampleSummary Summarize(const std::vector<double>& samples);

// The 97.5% quantile of Student's t with `degrees_of_freedom` >= 1.
double StudentT975(int degrees_of_freedom);

// 95% Wilson score interval of `successes` out of `trials` (> 0).
Interval WilsonInterval95(int successes, int trials);

// 95% percentile interval of `statistic` over `resamples` bootstrap
// resamples of the indices 0..count-1 (paired: one index picks both arms).
// Resamples where the statistic is undefined (nullopt) are skipped; empty
// when fewer than half are defined. Deterministic for `seed`.
std::optional<Interval> BootstrapInterval95(
    int count, const std::function<std::optional<double>(const std::vector<int>& indices)>& statistic,
    int resamples = 2000, std::uint64_t seed = 1);

}  // namespace rendezvous
