// The team messages (agent/team_messages.h) a robot streams to its cluster,
// over DDS: the topic of each kind, and the writers and readers of them all,
// made from one list. A new streamed message needs its TeamTopic here, its
// conversions and checks in transport/wire.h, and a place in
// kStreamedMessages; nothing in the processes changes. Map snapshots are
// not streamed: they go as a map and a trace from the agent's map thread
// (deployment/team_radio.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <tuple>

#include "agent/team_messages.h"
#include "transport/topics.h"
#include "transport/wire.h"

namespace rendezvous::dds {

template <typename Message>
struct TeamTopic;
template <>
struct TeamTopic<StampedPose> {
  static constexpr const auto& kTopic = topics::kPose;
};
template <>
struct TeamTopic<StampedScan> {
  static constexpr const auto& kTopic = topics::kFollowerScan;
};
template <>
struct TeamTopic<AgentStatus> {
  static constexpr const auto& kTopic = topics::kStatus;
};

template <typename Message>
using TeamSample = typename std::remove_reference_t<decltype(TeamTopic<Message>::kTopic)>::SampleType;

template <typename... Messages>
struct MessageList {};
using StreamedMessages = MessageList<StampedPose, StampedScan, AgentStatus>;

template <typename List>
class TeamWriters;
// One robot's writers of every streamed message, in its own partition.
template <typename... Messages>
class TeamWriters<MessageList<Messages...>> {
 public:
  TeamWriters(Participant& participant, const std::string& prefix, int self)
      : writers_(OpenWriter(participant, TeamTopic<Messages>::kTopic, prefix, self)...) {}

  template <typename Message>
  void Write(const Message& message) {
    wire::ToWire(message, [&](const TeamSample<Message>& sample) {
      std::get<std::unique_ptr<Writer<TeamSample<Message>>>>(writers_)->Write(sample, wire::PayloadBytes(sample));
    });
  }
  std::uint64_t bytes() const {
    return std::apply([](const auto&... writer) { return (writer->bytes() + ... + 0ull); }, writers_);
  }

 private:
  std::tuple<std::unique_ptr<Writer<TeamSample<Messages>>>...> writers_;
};

template <typename List>
class TeamReaders;
// Readers of every streamed message of one teammate, in its partition.
template <typename... Messages>
class TeamReaders<MessageList<Messages...>> {
 public:
  TeamReaders(Participant& participant, const std::string& prefix, int peer)
      : peer_(peer), readers_(OpenReader(participant, TeamTopic<Messages>::kTopic, prefix, peer)...) {}

  // Takes every sample, decodes and checks it, and hands each message from
  // this teammate to `handle` (a TeamMessage); a sample that does not
  // decode or check, or names another robot, goes to `warn(topic, what)`.
  template <typename Handle, typename Warn>
  void TakeAll(const wire::TeamBounds& bounds, const Handle& handle, const Warn& warn) {
    std::apply([&](auto&... reader) { (Take(*reader, bounds, handle, warn), ...); }, readers_);
  }

 private:
  template <typename Sample, typename Handle, typename Warn>
  void Take(Reader<Sample>& reader, const wire::TeamBounds& bounds, const Handle& handle, const Warn& warn) {
    reader.TakeEach([&](const Sample& sample) {
      try {
        auto message = wire::FromWire(sample);
        wire::CheckTeam(message, bounds);
        wire::CheckSender(message.robot_id, peer_, "robot_id");
        handle(TeamMessage(std::move(message)));
      } catch (const std::exception& error) {  // WireError, or a sample too large to hold.
        warn(reader.topic(), error.what());
      }
    });
  }

  const int peer_;
  std::tuple<std::unique_ptr<Reader<TeamSample<Messages>>>...> readers_;
};

}  // namespace rendezvous::dds
