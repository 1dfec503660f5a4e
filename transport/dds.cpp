#include "transport/dds.h"

#include "transport/dds_security.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <thread>
#include <vector>

namespace rendezvous::dds {

dds_return_t Check(dds_return_t result, const std::string& what) {
  if (result < 0) throw DdsError("DDS: " + what + " failed: " + dds_strretcode(result));
  return result;
}

namespace {

// The value of attribute `name` in the tag text `tag` ("" when absent).
std::string Attribute(const std::string& tag, const std::string& name) {
  for (std::size_t at = tag.find(name); at != std::string::npos; at = tag.find(name, at + 1)) {
    std::size_t i = at + name.size();
    const bool starts_word = at > 0 && std::isspace(static_cast<unsigned char>(tag[at - 1]));
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (!starts_word || i >= tag.size() || tag[i] != '=') continue;
    ++i;
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) continue;
    const std::size_t end = tag.find(tag[i], i + 1);
    return end == std::string::npos ? "" : tag.substr(i + 1, end - i - 1);
  }
  return "";
}

bool LoopbackAddress(std::string address) {
  if (const std::size_t colon = address.rfind(':'); colon != std::string::npos && address.find(':') == colon) {
    address = address.substr(0, colon);  // host:port
  }
  return address.rfind("127.", 0) == 0 || address == "localhost" || address == "::1" || address == "[::1]";
}

// Each `<element ...>` (or `<prefix:element ...>`) tag's text, and the text
// up to its closing tag (elements of one name do not nest in these configs).
std::vector<std::pair<std::string, std::string>> Elements(const std::string& xml, const std::string& element) {
  std::vector<std::pair<std::string, std::string>> found;
  for (std::size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
    std::size_t name_start = at + 1;
    std::size_t name_end = name_start;
    while (name_end < xml.size() && !std::isspace(static_cast<unsigned char>(xml[name_end])) && xml[name_end] != '>' &&
           xml[name_end] != '/') {
      ++name_end;
    }
    const std::string tag_name = xml.substr(name_start, name_end - name_start);
    std::string name = tag_name;
    if (const std::size_t colon = name.find(':'); colon != std::string::npos) name = name.substr(colon + 1);
    if (name != element) continue;
    const std::size_t tag_end = xml.find('>', at);
    if (tag_end == std::string::npos) break;
    const std::string tag = xml.substr(at, tag_end - at + 1);
    std::string text;
    if (tag.size() < 2 || tag[tag.size() - 2] != '/') {
      const std::size_t close = xml.find("</" + tag_name, tag_end);
      if (close != std::string::npos) text = xml.substr(tag_end + 1, close - tag_end - 1);
    }
    found.emplace_back(tag, text);
  }
  return found;
}

std::string Trimmed(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

}  // namespace

std::string LoopbackProblem(const std::string& config) {
  std::string xml = config;  // Without comments.
  for (std::size_t open = xml.find("<!--"); open != std::string::npos; open = xml.find("<!--", open)) {
    const std::size_t close = xml.find("-->", open);
    xml.erase(open, close == std::string::npos ? std::string::npos : close + 3 - open);
  }
  const auto domains = Elements(xml, "Domain");
  if (domains.empty()) return "it has no <Domain> element";
  for (const auto& [tag, text] : domains) {
    const auto interfaces = Elements(text, "NetworkInterface");
    const auto addresses = Elements(text, "NetworkInterfaceAddress");  // The older form.
    if (interfaces.empty() && addresses.empty()) {
      return "a <Domain> names no <NetworkInterface> (Cyclone would pick a non-loopback interface)";
    }
    for (const auto& [interface, _] : interfaces) {
      const std::string name = Attribute(interface, "name"), address = Attribute(interface, "address");
      if (!(name == "lo" || (name.empty() && LoopbackAddress(address)))) {
        return "interface " + Trimmed(interface) + " is not loopback (name=\"lo\" or a 127.x address)";
      }
    }
    for (const auto& [_, value] : addresses) {
      const std::string address = Trimmed(value);
      for (std::size_t start = 0; start <= address.size();) {
        const std::size_t comma = std::min(address.find(',', start), address.size());
        const std::string one = Trimmed(address.substr(start, comma - start));
        if (one != "lo" && !LoopbackAddress(one)) return "interface address '" + one + "' is not loopback";
        start = comma + 1;
      }
    }
    for (const auto& [peer, _] : Elements(text, "Peer")) {
      const std::string address = Attribute(peer, "address");
      if (!LoopbackAddress(address)) return "peer '" + address + "' is not loopback";
    }
  }
  return "";
}

namespace {
const char* const kShippedConfig = "file://" RENDEZVOUS_SOURCE_DIR "/config/cyclonedds-loopback.xml";
}  // namespace

bool IsShippedLoopbackConfig(const std::string& uri) { return uri == kShippedConfig; }

std::string RequireLoopbackConfig() {
  const std::string shipped = kShippedConfig;
  const char* current = std::getenv("CYCLONEDDS_URI");
  if (!current || !*current || shipped == current) {
    setenv("CYCLONEDDS_URI", shipped.c_str(), 1);
    return shipped;
  }
  // Cyclone's form: comma-separated parts, each a file, a file:// URI or XML.
  const std::string uri = current;
  std::size_t start = 0;
  while (start < uri.size()) {
    std::size_t end = uri.size();
    std::string part;
    if (uri[start] == '<') {
      part = uri.substr(start);  // Inline XML runs to the end.
    } else {
      end = std::min(uri.find(',', start), uri.size());
      std::string path = Trimmed(uri.substr(start, end - start));
      if (path.rfind("file://", 0) == 0) path = path.substr(7);
      std::ifstream file(path, std::ios::binary);
      if (!file) {
        throw DdsError("CYCLONEDDS_URI names '" + path + "', which cannot be read (unset it for the project's loopback config " +
                       shipped + ")");
      }
      part.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
    }
    if (const std::string problem = LoopbackProblem(part); !problem.empty()) {
      throw DdsError("CYCLONEDDS_URI '" + uri + "' does not bind loopback only: " + problem +
                     " (this project never runs DDS off loopback; unset it for " + shipped + ")");
    }
    start = end + 1;
  }
  return uri;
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

int MatchedWriters(dds_entity_t reader) {
  dds_subscription_matched_status_t status{};
  Check(dds_get_subscription_matched_status(reader, &status), "subscription matched status");
  return static_cast<int>(status.current_count);
}

int MatchedReaders(dds_entity_t writer) {
  dds_publication_matched_status_t status{};
  Check(dds_get_publication_matched_status(writer, &status), "publication matched status");
  return static_cast<int>(status.current_count);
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
