// An agent process's team over DDS: the node's radio (its own partition's
// writers), the roll call that holds the run until DDS has joined the
// agent to its whole team, the readers of its cluster mates (made and
// deleted as the link state changes: partitions cannot change in place in
// Cyclone 0.10, so nothing is heard from a robot outside the cluster), and
// the lane to the map thread, which encodes this robot's snapshots, decodes
// teammates' and runs the node's merges (ThreadedMerges).
//
// Threads: the control thread calls the radio's Send, Follow and
// TakeMessages; the election thread TakeElections; the map thread
// TakeSnapshots, Publish and the merges. Each reader is taken by one thread.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "agent/agent_node.h"
#include "common/grid.h"
#include "rendezvous.h"
#include "simulator/experiment/run_config.h"
#include "transport/dds.h"
#include "transport/rejection_log.h"
#include "transport/team_topics.h"
#include "transport/wire.h"

namespace rendezvous {

// What passes between the control thread and the map thread.
struct MapLane {
  std::mutex mutex;
  std::vector<std::shared_ptr<const MapSnapshot>> outgoing;  // To encode and send.
  std::vector<std::shared_ptr<const MapSnapshot>> arrived;   // Decoded, for the node.
  TeamAgent* merge = nullptr;                                // To run RunMerges on.
  std::atomic<bool> merge_done{true};
};

// The node's merges, run by the map thread (RunMapLane).
class ThreadedMerges final : public MergeRunner {
 public:
  explicit ThreadedMerges(MapLane& lane) : lane_(lane) {}
  void Start(TeamAgent& agent, double time_s) override;
  bool Done(double time_s) override;

 private:
  MapLane& lane_;
};

// The node's radio: streamed messages on this robot's writers, snapshots
// to the map lane.
class DdsTeamRadio final : public AgentRadio {
 public:
  DdsTeamRadio(dds::Participant& participant, const std::string& prefix, int self, MapLane& lane);
  void Send(TeamMessage message) override;
  // On the map thread: a snapshot as map and trace.
  void Publish(const MapSnapshot& snapshot);
  // Bytes of the process's other writers, added to bytes_sent.
  std::function<std::uint64_t()> other_bytes;
  std::uint64_t bytes_sent() const override;

 private:
  MapLane& lane_;
  dds::TeamWriters<dds::StreamedMessages> streamed_;
  std::unique_ptr<dds::Writer<rendezvous_msg_OccupancyGrid>> map_;
  std::unique_ptr<dds::Writer<rendezvous_msg_ExplorationTrace>> trace_;
};

// Before the run: whether DDS has joined this agent to the simulator and
// to every teammate. It reads each mate's election topic (whose writer the
// mate makes as it starts) and the simulator's run status: a reader matched
// with its writer means the two participants found each other and, under
// DDS Security, completed their handshake and allowed the endpoints. Each
// agent checks what reaches it, so once every agent has reported, the team
// is joined both ways. Cyclone DDS 0.10 never begins a failed handshake
// again while the peer stays known, so a pair can stay unjoined for good
// (inferred to be why one demo run's third robot never merged a map in
// 7200 s); an agent whose roll call stops making progress exits with
// kExitNotJoined and the launcher starts it again.
class RollCall {
 public:
  RollCall(dds::Participant& participant, const std::string& prefix, int self, int robots,
           dds_entity_t run_status_reader);
  // Who this agent does not hear yet ("the simulator", "agent N"); empty
  // when it hears all.
  std::vector<std::string> Unheard() const;
  // Whether it hears the simulator and every mate with a lower id: those
  // the launcher started before it or with it.
  bool HearsAllBefore() const;

 private:
  int self_;
  dds_entity_t run_status_reader_;
  std::vector<std::pair<int, std::unique_ptr<dds::Reader<rendezvous_msg_Election>>>> mates_;
};

// What a teammate's samples must satisfy, and how they decode.
struct TeamDecoding {
  wire::TeamBounds bounds;
  OccupancyMapOptions mapping;
  // > 0: every stamp snaps to the simulation's step grid (the simulator
  // stamps step * step_s), so the agent sees the very times batch mode's
  // agent sees: the wire's nanoseconds round them, and a periodic test at
  // exactly its period (t - last >= period) could then flip.
  double step_s = 0.0;
  double Snap(double time_s) const;
  // `value` with its stamp (time_s) snapped: every decoded message goes through this.
  template <typename Stamped>
  Stamped Snapped(Stamped value) const {
    value.time_s = Snap(value.time_s);
    return value;
  }
};

// What a process of `config`'s deployment accepts from the wire; a map may
// be as large as a robot could map of `building`.
TeamDecoding DecodingFor(const RunConfig& config, const GridLimits& building);

// Takes each sample of `reader`, decodes it with `decode` and hands the
// value to `handle`; one that does not decode or check (either may throw)
// goes to `rejections`.
template <typename Sample, typename Decode, typename Handle>
void TakeDecoded(dds::Reader<Sample>& reader, dds::RejectionLog& rejections, const Decode& decode,
                 const Handle& handle) {
  reader.TakeEach([&](const Sample& sample) {
    try {
      handle(decode(sample));
    } catch (const std::exception& error) {  // WireError, or a sample too large to hold.
      rejections.Drop(reader.topic(), error.what());
    }
  });
}

// TakeDecoded with wire::FromWire, stamps snapped to the step grid
// (TeamDecoding::Snapped).
template <typename Sample, typename Handle>
void TakeChecked(dds::Reader<Sample>& reader, const TeamDecoding& decoding, dds::RejectionLog& rejections,
                 const Handle& handle) {
  TakeDecoded(reader, rejections, [&](const Sample& sample) { return decoding.Snapped(wire::FromWire(sample)); },
              handle);
}

// Readers of the robot's cluster mates.
class ClusterReaders {
 public:
  ClusterReaders(dds::Participant& participant, std::string prefix, TeamDecoding decoding, dds::RejectionLog& rejections);

  // Control thread: readers for exactly `mates`.
  void Follow(const std::vector<int>& mates);
  // Control thread: every streamed message from a mate, to `handle`.
  void TakeMessages(const std::function<void(TeamMessage)>& handle);
  // Election thread: every election message from a mate.
  void TakeElections(const std::function<void(const ElectionMessage&)>& handle);
  // Map thread: the snapshots that are whole (map and trace of one epoch).
  std::vector<std::shared_ptr<const MapSnapshot>> TakeSnapshots();
  // Control thread: the mates followed for `after_s` wall seconds whose
  // writers DDS has still not matched (their election writer, made as they
  // start): a pair the transport keeps deaf while the radio model links
  // them. Each mate is looked at once per time it is followed, when its
  // `after_s` have passed.
  std::vector<int> NewlyDeaf(double after_s);

 private:
  struct Mate {
    Mate(dds::Participant& participant, const std::string& prefix, int peer);
    std::chrono::steady_clock::time_point followed = std::chrono::steady_clock::now();
    bool looked_at = false;  // By NewlyDeaf; control thread only.
    dds::TeamReaders<dds::StreamedMessages> streamed;
    std::unique_ptr<dds::Reader<rendezvous_msg_Election>> election;
    std::unique_ptr<dds::Reader<rendezvous_msg_OccupancyGrid>> map;
    std::unique_ptr<dds::Reader<rendezvous_msg_ExplorationTrace>> trace;
    std::optional<wire::ReceivedMap> received_map;
    std::optional<wire::ReceivedTrace> received_trace;
  };
  void Warn(const std::string& topic, const char* what) { rejections_.Drop(topic, what); }
  // Keeps in `latest` the newest sample of `reader` that decodes and names `peer`.
  template <typename Sample, typename Received, typename Decode>
  void TakeLatest(dds::Reader<Sample>& reader, int peer, std::optional<Received>* latest, const Decode& decode);
  // The mates as of now; each thread takes from them without the lock.
  std::vector<std::pair<int, std::shared_ptr<Mate>>> Current();

  dds::Participant& participant_;
  const std::string prefix_;
  const TeamDecoding decoding_;
  dds::RejectionLog& rejections_;
  std::mutex mutex_;  // Guards the map only: no thread waits for another's reading.
  std::map<int, std::shared_ptr<Mate>> mates_;
};

// One round of the map thread: sends what the node queued, runs a merge it
// started, hands whole snapshots from mates to the node.
void RunMapLane(MapLane& lane, DdsTeamRadio& radio, ClusterReaders& readers);

}  // namespace rendezvous
