#include "deployment/team_radio.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace rendezvous {
namespace {

// visit(value) for a streamed message (pose, scan, status); snapshots travel
// by the map lane instead.
template <typename Message, typename Visit>
void VisitStreamed(Message& message, const Visit& visit) {
  std::visit(
      [&](auto& value) {
        if constexpr (!std::is_same_v<std::decay_t<decltype(value)>, std::shared_ptr<const MapSnapshot>>) visit(value);
      },
      message);
}

}  // namespace

TeamDecoding DecodingFor(const RunConfig& config, const GridLimits& building) {
  TeamDecoding decoding{{config.robots, config.time_limit_s}, config.exploration.mapping, config.simulation.step_s};
  decoding.bounds.max_map_cells = wire::MaxMapCells(std::hypot(building.width, building.height) * building.resolution,
                                                    config.lidar.range_m, config.exploration.mapping.resolution_m);
  return decoding;
}

double TeamDecoding::Snap(double time_s) const {
  return step_s > 0.0 ? static_cast<double>(std::llround(time_s / step_s)) * step_s : time_s;
}

void ThreadedMerges::Start(TeamAgent& agent, double) {
  std::lock_guard<std::mutex> lock(lane_.mutex);
  lane_.merge_done = false;
  lane_.merge = &agent;
}

bool ThreadedMerges::Done(double) { return lane_.merge_done; }

DdsTeamRadio::DdsTeamRadio(dds::Participant& participant, const std::string& prefix, int self, MapLane& lane)
    : lane_(lane),
      streamed_(participant, prefix, self),
      map_(dds::OpenWriter(participant, dds::topics::kMap, prefix, self)),
      trace_(dds::OpenWriter(participant, dds::topics::kTrace, prefix, self)) {}

void DdsTeamRadio::Send(TeamMessage message) {
  if (auto* snapshot = std::get_if<std::shared_ptr<const MapSnapshot>>(&message)) {
    std::lock_guard<std::mutex> lock(lane_.mutex);
    lane_.outgoing.push_back(std::move(*snapshot));
    return;
  }
  VisitStreamed(message, [this](const auto& value) { streamed_.Write(value); });
}

void DdsTeamRadio::Publish(const MapSnapshot& snapshot) {
  wire::MapToWire(snapshot, [&](const rendezvous_msg_OccupancyGrid& grid) { map_->Write(grid, wire::PayloadBytes(grid)); });
  wire::TraceToWire(snapshot, [&](const rendezvous_msg_ExplorationTrace& trace) {
    trace_->Write(trace, wire::PayloadBytes(trace));
  });
}

std::uint64_t DdsTeamRadio::bytes_sent() const {
  return streamed_.bytes() + map_->bytes() + trace_->bytes() + (other_bytes ? other_bytes() : 0);
}

RollCall::RollCall(dds::Participant& participant, const std::string& prefix, int self, int robots,
                   dds_entity_t run_status_reader)
    : self_(self), run_status_reader_(run_status_reader) {
  for (int peer = 0; peer < robots; ++peer) {
    if (peer != self) mates_.emplace_back(peer, dds::OpenReader(participant, dds::topics::kElection, prefix, peer));
  }
}

std::vector<std::string> RollCall::Unheard() const {
  std::vector<std::string> unheard;
  if (dds::MatchedWriters(run_status_reader_) == 0) unheard.push_back("the simulator");
  for (const auto& [peer, reader] : mates_) {
    if (dds::MatchedWriters(reader->get()) == 0) unheard.push_back("agent " + std::to_string(peer));
  }
  return unheard;
}

bool RollCall::HearsAllBefore() const {
  if (dds::MatchedWriters(run_status_reader_) == 0) return false;
  return std::all_of(mates_.begin(), mates_.end(), [this](const auto& mate) {
    return mate.first > self_ || dds::MatchedWriters(mate.second->get()) > 0;
  });
}

ClusterReaders::Mate::Mate(dds::Participant& participant, const std::string& prefix, int peer)
    : streamed(participant, prefix, peer),
      election(dds::OpenReader(participant, dds::topics::kElection, prefix, peer)),
      map(dds::OpenReader(participant, dds::topics::kMap, prefix, peer)),
      trace(dds::OpenReader(participant, dds::topics::kTrace, prefix, peer)) {}

ClusterReaders::ClusterReaders(dds::Participant& participant, std::string prefix, TeamDecoding decoding,
                               dds::RejectionLog& rejections)
    : participant_(participant), prefix_(std::move(prefix)), decoding_(std::move(decoding)), rejections_(rejections) {}

void ClusterReaders::Follow(const std::vector<int>& mates) {
  std::vector<int> joined;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = mates_.begin(); it != mates_.end();) {
      it = std::find(mates.begin(), mates.end(), it->first) == mates.end() ? mates_.erase(it) : std::next(it);
    }
    for (const int peer : mates) {
      if (!mates_.count(peer)) joined.push_back(peer);
    }
  }
  // Made outside the lock: the other threads go on reading meanwhile.
  for (const int peer : joined) {
    auto mate = std::make_shared<Mate>(participant_, prefix_, peer);
    std::lock_guard<std::mutex> lock(mutex_);
    mates_.emplace(peer, std::move(mate));
  }
}

std::vector<std::pair<int, std::shared_ptr<ClusterReaders::Mate>>> ClusterReaders::Current() {
  std::lock_guard<std::mutex> lock(mutex_);
  return {mates_.begin(), mates_.end()};
}

void ClusterReaders::TakeMessages(const std::function<void(TeamMessage)>& handle) {
  const auto warn = [this](const std::string& topic, const char* what) { Warn(topic, what); };
  const auto snapped = [&](TeamMessage message) {
    VisitStreamed(message, [this](auto& value) { value = decoding_.Snapped(std::move(value)); });
    handle(std::move(message));
  };
  for (auto& [peer, mate] : Current()) mate->streamed.TakeAll(decoding_.bounds, snapped, warn);
}

void ClusterReaders::TakeElections(const std::function<void(const ElectionMessage&)>& handle) {
  for (auto& [peer, mate] : Current()) {
    mate->election->TakeEach([&, peer = peer](const rendezvous_msg_Election& sample) {
      try {
        const ElectionMessage message = wire::FromWire(sample);
        wire::CheckSender(message.sender, peer, "sender");
        handle(message);
      } catch (const std::exception& error) {
        Warn(mate->election->topic(), error.what());
      }
    });
  }
}

std::vector<int> ClusterReaders::NewlyDeaf(double after_s) {
  std::vector<int> deaf;
  const auto now = std::chrono::steady_clock::now();
  for (auto& [peer, mate] : Current()) {
    if (mate->looked_at || now - mate->followed < std::chrono::duration<double>(after_s)) continue;
    mate->looked_at = true;
    if (dds::MatchedWriters(mate->election->get()) == 0) deaf.push_back(peer);
  }
  return deaf;
}

template <typename Sample, typename Received, typename Decode>
void ClusterReaders::TakeLatest(dds::Reader<Sample>& reader, int peer, std::optional<Received>* latest,
                                const Decode& decode) {
  TakeDecoded(reader, rejections_, decode, [&](Received received) {
    wire::CheckSender(received.robot_id, peer, "robot_id");
    latest->reset();
    latest->emplace(std::move(received));
  });
}

std::vector<std::shared_ptr<const MapSnapshot>> ClusterReaders::TakeSnapshots() {
  std::vector<std::shared_ptr<const MapSnapshot>> whole;
  for (auto& [peer, mate] : Current()) {
    TakeLatest(*mate->map, peer, &mate->received_map, [&](const rendezvous_msg_OccupancyGrid& sample) {
      wire::CheckMapSize(sample, decoding_.bounds);
      return wire::MapFromWire(sample, decoding_.mapping);
    });
    TakeLatest(*mate->trace, peer, &mate->received_trace, [&](const rendezvous_msg_ExplorationTrace& sample) {
      return wire::TraceFromWire(sample, decoding_.mapping);
    });
    if (mate->received_map && mate->received_trace && mate->received_map->epoch == mate->received_trace->epoch) {
      whole.push_back(std::make_shared<const MapSnapshot>(
          MapSnapshot{peer, decoding_.Snap(mate->received_map->time_s), mate->received_map->epoch, std::move(mate->received_map->map),
                      std::move(mate->received_trace->trace)}));
      mate->received_map.reset();
      mate->received_trace.reset();
    }
  }
  return whole;
}

void RunMapLane(MapLane& lane, DdsTeamRadio& radio, ClusterReaders& readers) {
  std::vector<std::shared_ptr<const MapSnapshot>> outgoing;
  TeamAgent* merge = nullptr;
  {
    std::lock_guard<std::mutex> lock(lane.mutex);
    outgoing.swap(lane.outgoing);
    std::swap(merge, lane.merge);
  }
  for (const auto& snapshot : outgoing) radio.Publish(*snapshot);
  if (merge) {
    merge->RunMerges();
    lane.merge_done = true;
  }
  std::vector<std::shared_ptr<const MapSnapshot>> arrived = readers.TakeSnapshots();
  if (!arrived.empty()) {
    std::lock_guard<std::mutex> lock(lane.mutex);
    for (auto& snapshot : arrived) lane.arrived.push_back(std::move(snapshot));
  }
}

}  // namespace rendezvous
