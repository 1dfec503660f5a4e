// Wall-clock samples per named component, summarised as medians for the
// benchmark. Components timed on a worker pool's threads overlap in time.
// Collecting is optional: code takes a nullable pointer.
#pragma once

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace rendezvous {

class TimingStats {
 public:
  // Safe from several threads at once (a run's robots on a worker pool).
  void Add(const std::string& component, double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_[component].push_back(seconds);
  }

  // Component name -> samples, sorted by name.
  const std::map<std::string, std::vector<double>>& samples() const { return samples_; }

  static double Median(std::vector<double> values) {
    if (values.empty()) return 0.0;
    const size_t middle = values.size() / 2;
    std::nth_element(values.begin(), values.begin() + middle, values.end());
    if (values.size() % 2 == 1) return values[middle];
    const double upper = values[middle];
    return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + middle));
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::vector<double>> samples_;
};

// Adds the lifetime of the scope to `stats` under `component`; no-op when null.
class ScopedTimer {
 public:
  ScopedTimer(TimingStats* stats, const char* component)
      : stats_(stats), component_(component), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    if (stats_ == nullptr) return;
    stats_->Add(component_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  TimingStats* stats_;
  const char* component_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace rendezvous
