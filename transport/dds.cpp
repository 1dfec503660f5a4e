#include "transport/dds.h"

#include "transport/dds_security.h"

#include <cstdlib>
#include <thread>

namespace rendezvous::dds {

dds_return_t Check(dds_return_t result, const std::string& what) {
  if (result < 0) throw DdsError("DDS: " + what + " failed: " + dds_strretcode(result));
  return result;
}

std::string RequireLoopbackConfig() {
  const std::string shipped = std::string("file://") + RENDEZVOUS_SOURCE_DIR "/config/cyclonedds-loopback.xml";
  const char* current = std::getenv("CYCLONEDDS_URI");
  if (current && *current && shipped != current) {
    throw DdsError(std::string("CYCLONEDDS_URI is '") + current + "', not the project's loopback config " + shipped +
                   " (unset it, or set it to that file)");
  }
  setenv("CYCLONEDDS_URI", shipped.c_str(), 1);
  return shipped;
}

Participant::Participant(dds_domainid_t domain, const SecurityFiles* security) {
  RequireLoopbackConfig();
  dds_qos_t* qos = nullptr;
  if (security) {
    qos = dds_create_qos();
    try {
      SetSecurityQos(qos, *security);
    } catch (...) {
      dds_delete_qos(qos);
      throw;
    }
  }
  const dds_entity_t participant = dds_create_participant(domain, qos, nullptr);
  if (qos) dds_delete_qos(qos);
  participant_ = Entity(Check(participant, security ? "create secured participant (see the security plugins' log above)"
                                                    : "create participant"));
}

dds_entity_t Participant::Topic(const std::string& name, const dds_topic_descriptor_t* descriptor) {
  const auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  const dds_entity_t topic = Check(dds_create_topic(get(), descriptor, name.c_str(), nullptr, nullptr), "create topic " + name);
  topics_.emplace(name, topic);
  return topic;
}

bool SomeoneWrites(const Participant& participant, const std::string& topic, const std::string& partition,
                   std::chrono::milliseconds wait) {
  Entity reader(Check(dds_create_reader(participant.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                      "create built-in publication reader"));
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (true) {
    constexpr int kBatch = 32;
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t taken = dds_take(reader.get(), samples, infos, kBatch, kBatch);
    bool found = false;
    for (dds_return_t i = 0; i < taken; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* endpoint = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (endpoint->topic_name == nullptr || topic != endpoint->topic_name) continue;
      uint32_t count = 0;
      char** names = nullptr;
      if (endpoint->qos && dds_qget_partition(endpoint->qos, &count, &names)) {
        for (uint32_t n = 0; n < count; ++n) {
          found |= partition == names[n];
          dds_free(names[n]);
        }
        dds_free(names);
      }
    }
    if (taken > 0) dds_return_loan(reader.get(), samples, taken);
    if (found) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

dds_qos_t* MakePartitionQos(const std::string& partition) {
  dds_qos_t* qos = dds_create_qos();
  const char* names[] = {partition.c_str()};
  dds_qset_partition(qos, 1, names);
  return qos;
}

dds_qos_t* MakeEndpointQos(const QosSettings& settings) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, settings.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(1));
  dds_qset_durability(qos, settings.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, settings.depth);
  return qos;
}

}  // namespace rendezvous::dds
