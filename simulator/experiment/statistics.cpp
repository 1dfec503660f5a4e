#include "simulator/experiment/statistics.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace rendezvous {

SampleSummary Summarize(const std::vector<double>& samples) {
  SampleSummary summary;
  summary.count = static_cast<int>(samples.size());
  if (samples.empty()) return summary;
  double sum = 0.0;
  for (const double sample : samples) sum += sample;
  const double mean = sum / samples.size();
  summary.mean = mean;
  if (samples.size() < 2) return summary;
  double squares = 0.0;
  for (const double sample : samples) squares += (sample - mean) * (sample - mean);
  const double stddev = std::sqrt(squares / (samples.size() - 1));
  summary.stddev = stddev;
  const double half_width = StudentT975(summary.count - 1) * stddev / std::sqrt(static_cast<double>(summary.count));
  summary.mean_ci95 = Interval{mean - half_width, mean + half_width};
  return summary;
}

double StudentT975(int degrees_of_freedom) {
  static const double kTable[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                  2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                  2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  const int df = std::max(1, degrees_of_freedom);
  if (df <= 30) return kTable[df - 1];
  // Cornish-Fisher expansion around the normal quantile; < 1e-3 off beyond 30.
  const double z = 1.959964;
  return z + (z * z * z + z) / (4.0 * df) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96.0 * df * df);
}

Interval WilsonInterval95(int successes, int trials) {
  const double z = 1.959964;
  const double n = trials;
  const double p = successes / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z / (1 + z * z / n) * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::optional<Interval> BootstrapInterval95(
    int count, const std::function<std::optional<double>(const std::vector<int>& indices)>& statistic,
    int resamples, std::uint64_t seed) {
  if (count < 2) return std::nullopt;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, count - 1);
  std::vector<double> values;
  std::vector<int> indices(count);
  for (int resample = 0; resample < resamples; ++resample) {
    for (int& index : indices) index = pick(rng);
    if (const std::optional<double> value = statistic(indices)) values.push_back(*value);
  }
  if (values.size() * 2 < static_cast<size_t>(resamples)) return std::nullopt;
  std::sort(values.begin(), values.end());
  const auto at = [&values](double quantile) {
    return values[std::min(values.size() - 1, static_cast<size_t>(quantile * (values.size() - 1) + 0.5))];
  };
  return Interval{at(0.025), at(0.975)};
}

}  // namespace rendezvous
