// Thin RAII wrappers over the Cyclone DDS C API (0.10): a participant with
// its topics, and typed writers and readers bound to one partition. Entities
// are deleted with their owner; errors throw DdsError naming the call, the
// topic and Cyclone's message. Nothing is created or deleted inside a
// listener (there are none): callers poll or wait.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include <dds/dds.h>

namespace rendezvous::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws DdsError when `result` is a DDS error code.
dds_return_t Check(dds_return_t result, const std::string& what);

// One owned DDS entity, deleted (with its children) on destruction.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      Reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { Reset(); }
  dds_entity_t get() const { return handle_; }
  void Reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

struct QosSettings {
  bool reliable = true;
  bool transient_local = false;  // Late joiners get the last `depth` samples.
  int depth = 1;                 // Keep-last history per instance.
};

// The CYCLONEDDS_URI every process of this project runs with. Unset or
// empty: the shipped loopback-only config (config/cyclonedds-loopback.xml),
// set in this process's environment for it and its children. A user's own
// (files, file:// URIs or inline XML, comma-separated, as Cyclone reads
// them) is kept when every part binds loopback only (LoopbackProblem);
// otherwise it is refused with DdsError naming the reason: the project never
// runs DDS off loopback. Returns the URI in force.
std::string RequireLoopbackConfig();
// Whether `uri` (as RequireLoopbackConfig returns it) is the shipped config.
bool IsShippedLoopbackConfig(const std::string& uri);
// The participants the shipped config lets one host have on a domain (its
// MaxAutoParticipantIndex): the next one fails to find a participant index.
inline constexpr int kShippedConfigParticipants = 48;

// Why the Cyclone DDS configuration `xml` might send off this host, or ""
// when it binds loopback only: every <Domain> lists network interfaces and
// each is "lo" or a 127.0.0.0/8 address, and every <Peer> is loopback
// (127.0.0.0/8, localhost, ::1). A config without interfaces is refused:
// Cyclone would pick the first non-loopback one.
std::string LoopbackProblem(const std::string& xml);

struct SecurityFiles;  // transport/dds_security.h

class Participant {
 public:
  // `security`, when set, makes a secured participant (transport/dds_security.h).
  explicit Participant(dds_domainid_t domain, const SecurityFiles* security = nullptr);
  dds_entity_t get() const { return participant_.get(); }
  // The topic `name` of `descriptor`'s type, created once per participant.
  dds_entity_t Topic(const std::string& name, const dds_topic_descriptor_t* descriptor);

 private:
  Entity participant_;
  std::map<std::string, dds_entity_t> topics_;
};

// Whether another participant on the domain writes `topic` in
// `partition`, as discovery shows within `wait` (built-in publication
// topic): a deployment already using a partition prefix.
bool SomeoneWrites(const Participant& participant, const std::string& topic, const std::string& partition,
                   std::chrono::milliseconds wait);

// How many writers `reader` is matched with, and readers `writer` is: the
// current count of endpoints discovered and, under DDS Security, of
// participants authenticated and allowed to talk to it.
int MatchedWriters(dds_entity_t reader);
int MatchedReaders(dds_entity_t writer);

// QoS of a publisher or subscriber in `partition`, and of a reader or
// writer with `qos`; the caller deletes them.
dds_qos_t* MakePartitionQos(const std::string& partition);
dds_qos_t* MakeEndpointQos(const QosSettings& qos);

// Writes samples of one topic in one partition. Write may be called from
// one thread while others read bytes().
template <typename Sample>
class Writer {
 public:
  Writer(Participant& participant, const std::string& topic, const dds_topic_descriptor_t* descriptor,
         const std::string& partition, const QosSettings& qos)
      : topic_(topic) {
    dds_qos_t* group = MakePartitionQos(partition);
    publisher_ = Entity(Check(dds_create_publisher(participant.get(), group, nullptr), "create publisher " + topic));
    dds_delete_qos(group);
    dds_qos_t* settings = MakeEndpointQos(qos);
    const dds_entity_t writer = dds_create_writer(publisher_.get(), participant.Topic(topic, descriptor), settings, nullptr);
    dds_delete_qos(settings);
    writer_ = Entity(Check(writer, "create writer " + topic));
  }
  // `payload_bytes` (the sample's size as the caller counts it) adds to bytes().
  void Write(const Sample& sample, std::size_t payload_bytes) {
    Check(dds_write(writer_.get(), &sample), "write " + topic_);
    bytes_ += payload_bytes;
  }
  std::uint64_t bytes() const { return bytes_; }
  dds_entity_t get() const { return writer_.get(); }

 private:
  std::string topic_;
  Entity publisher_, writer_;
  std::atomic<std::uint64_t> bytes_{0};  // Read from other threads.
};

// Reads samples of one topic from one partition.
template <typename Sample>
class Reader {
 public:
  Reader(Participant& participant, const std::string& topic, const dds_topic_descriptor_t* descriptor,
         const std::string& partition, const QosSettings& qos)
      : topic_(topic) {
    dds_qos_t* group = MakePartitionQos(partition);
    subscriber_ = Entity(Check(dds_create_subscriber(participant.get(), group, nullptr), "create subscriber " + topic));
    dds_delete_qos(group);
    dds_qos_t* settings = MakeEndpointQos(qos);
    const dds_entity_t reader = dds_create_reader(subscriber_.get(), participant.Topic(topic, descriptor), settings, nullptr);
    dds_delete_qos(settings);
    reader_ = Entity(Check(reader, "create reader " + topic));
  }
  // Takes every sample available and calls `handle(sample)` for each one
  // with valid data, in arrival order; returns how many it handled.
  template <typename Handle>
  int TakeEach(Handle&& handle) {
    constexpr int kBatch = 16;
    int handled = 0;
    for (;;) {
      void* samples[kBatch] = {nullptr};
      dds_sample_info_t infos[kBatch];
      const dds_return_t count = Check(dds_take(reader_.get(), samples, infos, kBatch, kBatch), "take " + topic_);
      for (int index = 0; index < count; ++index) {
        if (!infos[index].valid_data) continue;
        handle(*static_cast<const Sample*>(samples[index]));
        ++handled;
      }
      if (count > 0) dds_return_loan(reader_.get(), samples, count);
      if (count < kBatch) return handled;
    }
  }
  dds_entity_t get() const { return reader_.get(); }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  Entity subscriber_, reader_;
};


}  // namespace rendezvous::dds
