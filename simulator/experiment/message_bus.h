// The in-process message bus of batch runs: what one robot sends reaches the
// robots of its cluster after a latency; a best-effort message may be lost,
// a reliable one (a map snapshot, as DDS's reliable latched topics deliver
// it) is not. Clusters are the simulator's (it alone knows true poses and
// walls); a message is delivered only if sender and recipient are still in
// one cluster when it arrives. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

namespace rendezvous {

struct BusOptions {
  double latency_s = 0.02;
  double loss_probability = 0.0;
};

template <typename Message>
class InProcessBus {
 public:
  InProcessBus(int robot_count, const BusOptions& options, std::uint64_t seed)
      : options_(options), rng_(seed), cluster_of_(robot_count, 0), inboxes_(robot_count) {
    for (int robot = 0; robot < robot_count; ++robot) cluster_of_[robot] = robot;
  }

  double latency_s() const { return options_.latency_s; }
  // Cluster label per robot; robots with equal labels can talk.
  void SetClusters(std::vector<int> cluster_of) { cluster_of_ = std::move(cluster_of); }
  bool SameCluster(int a, int b) const { return cluster_of_[a] == cluster_of_[b]; }

  enum class Delivery { kBestEffort, kReliable };

  // To every other robot of the sender's cluster.
  void Broadcast(int sender, double time_s, const Message& message, Delivery delivery = Delivery::kBestEffort) {
    for (int recipient = 0; recipient < static_cast<int>(inboxes_.size()); ++recipient) {
      if (recipient != sender) Send(sender, recipient, time_s, message, delivery);
    }
  }
  // To one robot, if it is in the sender's cluster.
  void Send(int sender, int recipient, double time_s, const Message& message,
            Delivery delivery = Delivery::kBestEffort) {
    if (!SameCluster(sender, recipient)) return;
    if (delivery == Delivery::kBestEffort && options_.loss_probability > 0.0 &&
        std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < options_.loss_probability) {
      return;
    }
    inboxes_[recipient].push_back({time_s + options_.latency_s, sender, message});
  }

  // The messages for `recipient` due by `time_s`, in sending order.
  std::vector<Message> Deliver(int recipient, double time_s) {
    std::vector<Message> due;
    std::deque<Pending>& inbox = inboxes_[recipient];
    while (!inbox.empty() && inbox.front().arrival_s <= time_s) {
      if (SameCluster(inbox.front().sender, recipient)) due.push_back(inbox.front().message);
      inbox.pop_front();
    }
    return due;
  }

 private:
  struct Pending {
    double arrival_s;
    int sender;
    Message message;
  };
  const BusOptions options_;
  std::mt19937_64 rng_;
  std::vector<int> cluster_of_;
  std::vector<std::deque<Pending>> inboxes_;  // Constant latency keeps each in arrival order.
};

}  // namespace rendezvous
