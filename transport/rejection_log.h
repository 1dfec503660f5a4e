// Wire samples a deployment process rejects, reported without flooding its
// log: the first `burst` per topic get a line each with the reason, after
// that one line per topic and period says how many more were dropped. The
// counts per topic go into result.json. Thread-safe (an agent's election
// thread rejects samples too).
#pragma once

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

namespace rendezvous::dds {

class RejectionLog {
 public:
  using Clock = std::chrono::steady_clock;

  explicit RejectionLog(std::string process, int burst = 5, Clock::duration period = std::chrono::seconds(10))
      : process_(std::move(process)), burst_(burst), period_(period) {}
  RejectionLog(const RejectionLog&) = delete;
  RejectionLog& operator=(const RejectionLog&) = delete;
  ~RejectionLog() { Flush(); }

  void Drop(const std::string& topic, const std::string& why) {
    std::lock_guard<std::mutex> lock(mutex_);
    Topic& entry = topics_[topic];
    ++entry.total;
    const Clock::time_point now = Clock::now();
    if (entry.total <= burst_) {
      std::fprintf(stderr, "%s: dropped a %s sample: %s%s\n", process_.c_str(), topic.c_str(), why.c_str(),
                   entry.total == burst_ ? " (more on this topic are counted, one line per 10 s)" : "");
      entry.last_line = now;
      return;
    }
    ++entry.unreported;
    entry.last_why = why;
    if (now - entry.last_line >= period_) Report(topic, &entry, now);
  }

  // Reports what is still unreported (at the end of a run).
  void Flush() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [topic, entry] : topics_) {
      if (entry.unreported > 0) Report(topic, &entry, Clock::now());
    }
  }

  // {"topic": samples dropped}, for result.json.
  nlohmann::json Counts() const {
    std::lock_guard<std::mutex> lock(mutex_);
    nlohmann::json counts = nlohmann::json::object();
    for (const auto& [topic, entry] : topics_) counts[topic] = entry.total;
    return counts;
  }

 private:
  struct Topic {
    long total = 0;
    long unreported = 0;
    std::string last_why;
    Clock::time_point last_line;
  };

  void Report(const std::string& topic, Topic* entry, Clock::time_point now) {
    std::fprintf(stderr, "%s: dropped %ld more %s samples (last: %s)\n", process_.c_str(), entry->unreported,
                 topic.c_str(), entry->last_why.c_str());
    entry->unreported = 0;
    entry->last_line = now;
  }

  const std::string process_;
  const long burst_;
  const Clock::duration period_;
  mutable std::mutex mutex_;
  std::map<std::string, Topic> topics_;
};

}  // namespace rendezvous::dds
