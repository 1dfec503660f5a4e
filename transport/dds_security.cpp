#include "transport/dds_security.h"

#include <fcntl.h>
#include <spawn.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "transport/dds.h"
#include "transport/topics.h"

extern char** environ;

namespace rendezvous::dds {
namespace {

namespace fs = std::filesystem;

std::string PluginPath(const std::string& name) { return std::string(RENDEZVOUS_DDS_SECURITY_DIR) + "/" + name; }

std::string UtcText(std::chrono::system_clock::time_point when) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(when);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out.flush()) throw DdsError("DDS Security: cannot write " + path.string());
}

// Runs openssl with `arguments` in `directory`, its output into openssl.log there.
void Openssl(const fs::path& directory, const std::vector<std::string>& arguments) {
  std::vector<std::string> words = {"openssl"};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  const std::string log = (directory / "openssl.log").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addchdir_np(&actions, directory.c_str());
  pid_t pid = -1;
  const int spawned = posix_spawnp(&pid, "openssl", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw DdsError("DDS Security: cannot run openssl (" + std::string(std::strerror(spawned)) +
                   "): install it (apt-get install openssl) or launch with --insecure");
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  throw DdsError("DDS Security: openssl " + arguments.front() + " failed: " + last);
}

void AddPublish(std::ostringstream& out, const char* kind, const std::vector<std::string>& topics,
                const std::vector<std::string>& partitions) {
  out << "        <" << kind << ">\n          <topics>\n";
  for (const std::string& topic : topics) out << "            <topic>" << topic << "</topic>\n";
  out << "          </topics>\n          <partitions>\n";
  for (const std::string& partition : partitions) out << "            <partition>" << partition << "</partition>\n";
  out << "          </partitions>\n        </" << kind << ">\n";
}

}  // namespace

std::string SimRole() { return "sim"; }
std::string AgentRole(int robot) { return "agent_" + std::to_string(robot); }
std::string ObserverRole() { return "observer"; }

std::string SubjectOf(const std::string& role) { return "CN=rendezvous " + role + ",O=rendezvous deployment"; }

SecurityFiles SecurityFilesIn(const std::string& directory, const std::string& role) {
  const fs::path base(directory);
  return {(base / "ca.pem").string(), (base / (role + ".pem")).string(), (base / (role + ".key")).string(),
          (base / "governance.p7s").string(), (base / ("permissions_" + role + ".p7s")).string()};
}

void SetSecurityQos(dds_qos_t* qos, const SecurityFiles& files) {
  for (const std::string* file : {&files.ca, &files.certificate, &files.private_key, &files.governance, &files.permissions}) {
    std::error_code error;
    if (!fs::is_regular_file(*file, error)) throw DdsError("DDS Security: " + *file + ": no such file");
  }
  const struct {
    const char* name;
    std::string value;
  } properties[] = {
      {"dds.sec.auth.library.path", PluginPath("libdds_security_auth.so")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", PluginPath("libdds_security_crypto.so")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", PluginPath("libdds_security_ac.so")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", "file:" + files.ca},
      {"dds.sec.auth.identity_certificate", "file:" + files.certificate},
      {"dds.sec.auth.private_key", "file:" + files.private_key},
      {"dds.sec.access.permissions_ca", "file:" + files.ca},
      {"dds.sec.access.governance", "file:" + files.governance},
      {"dds.sec.access.permissions", "file:" + files.permissions},
  };
  for (const auto& property : properties) dds_qset_prop(qos, property.name, property.value.c_str());
}

std::string GovernanceXml(int domain) {
  std::ostringstream out;
  out << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>)" << domain << R"(</id>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
  return out.str();
}

std::string PermissionsXml(const std::string& role, int domain, const std::string& prefix, int robots,
                           const std::string& not_before, const std::string& not_after) {
  std::ostringstream out;
  out << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" << role << R"(">
      <subject_name>)" << SubjectOf(role) << R"(</subject_name>
      <validity>
        <not_before>)" << not_before << R"(</not_before>
        <not_after>)" << not_after << R"(</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id>)" << domain << R"(</id>
        </domains>
)";
  // Topics by partition, from the topic table; "robot_*/<name>" for a
  // per-robot topic of any robot.
  using Rules = std::map<std::string, std::vector<std::string>>;
  Rules publish, subscribe;
  const auto any_robot = [&](const TopicRow& topic) { return topic.per_robot ? std::string("robot_*/") + topic.name : std::string(topic.name); };
  const auto any_partition = [&](const TopicRow& topic) {
    return topic.partition == Partition::kSim ? SimPartition(prefix) : prefix + "/robot_*";
  };
  if (role == SimRole()) {
    for (const TopicRow* topic : topics::kAll) {
      if (topic->writer == Side::kSimulator) {
        for (int robot = 0; robot < (topic->per_robot ? robots : 1); ++robot) {
          publish[PartitionOf(*topic, prefix, robot)].push_back(TopicName(*topic, robot));
        }
      }
      if (topic->simulator_reads) subscribe[any_partition(*topic)].push_back(any_robot(*topic));
    }
  } else if (role == ObserverRole()) {
    subscribe[prefix + "/*"].push_back("*");
  } else {
    const int self = std::stoi(role.substr(role.find('_') + 1));
    for (const TopicRow* topic : topics::kAll) {
      if (topic->writer == Side::kRobot) publish[PartitionOf(*topic, prefix, self)].push_back(TopicName(*topic, self));
      if (topic->robot_reads) subscribe[PartitionOf(*topic, prefix, self)].push_back(TopicName(*topic, self));
      if (topic->mates_read) subscribe[any_partition(*topic)].push_back(any_robot(*topic));
    }
  }
  for (const auto& [partition, names] : publish) AddPublish(out, "publish", names, {partition});
  for (const auto& [partition, names] : subscribe) AddPublish(out, "subscribe", names, {partition});
  out << R"(      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return out.str();
}

DeploymentCredentials::DeploymentCredentials(int domain, const std::string& prefix, int robots,
                                             const std::string& parent) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string base = !parent.empty() ? parent : tmp && *tmp ? tmp : "/tmp";
  // A launcher killed with -9 leaves its directory: remove those of launchers that are gone.
  constexpr const char* kStem = "rendezvous-credentials-";
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(base, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kStem, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + std::strlen(kStem), nullptr, 10);
    if (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), error);
  }
  std::string pattern = base + "/" + kStem + std::to_string(getpid()) + "-XXXXXX";
  if (!mkdtemp(pattern.data())) {
    throw DdsError("DDS Security: cannot make a directory like " + pattern + ": " + std::strerror(errno));
  }
  directory_ = pattern;  // mkdtemp made it 0700.
  try {
    Make(domain, prefix, robots);
  } catch (...) {
    std::error_code error;
    fs::remove_all(directory_, error);
    throw;
  }
}

DeploymentCredentials::~DeploymentCredentials() {
  std::error_code error;
  fs::remove_all(directory_, error);
}

void DeploymentCredentials::Make(int domain, const std::string& prefix, int robots) {
  const fs::path directory(directory_);
  const std::vector<std::string> key = {"-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"};
  const auto with_key = [&key](std::vector<std::string> head, const std::vector<std::string>& tail) {
    head.insert(head.end(), key.begin(), key.end());
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  };
  Openssl(directory, with_key({"req", "-x509"}, {"-keyout", "ca.key", "-out", "ca.pem", "-days", "8", "-subj",
                                                 "/O=rendezvous deployment/CN=rendezvous " + prefix + " CA"}));
  const auto now = std::chrono::system_clock::now();
  const std::string not_before = UtcText(now - std::chrono::hours(1));
  const std::string not_after = UtcText(now + std::chrono::hours(24 * 7));
  const auto sign = [&](const std::string& document, const std::string& name) {
    WriteFile(directory / (name + ".xml"), document);
    Openssl(directory, {"smime", "-sign", "-text", "-in", name + ".xml", "-out", name + ".p7s", "-signer", "ca.pem",
                        "-inkey", "ca.key"});
  };
  sign(GovernanceXml(domain), "governance");
  std::vector<std::string> roles = {SimRole(), ObserverRole()};
  for (int robot = 0; robot < robots; ++robot) roles.push_back(AgentRole(robot));
  for (const std::string& role : roles) {
    // The subject, most significant part first as openssl wants it.
    const std::string subject = "/O=rendezvous deployment/CN=rendezvous " + role;
    Openssl(directory, with_key({"req"}, {"-keyout", role + ".key", "-out", role + ".csr", "-subj", subject}));
    Openssl(directory, {"x509", "-req", "-in", role + ".csr", "-CA", "ca.pem", "-CAkey", "ca.key", "-CAcreateserial",
                        "-out", role + ".pem", "-days", "8"});
    sign(PermissionsXml(role, domain, prefix, robots, not_before, not_after), "permissions_" + role);
  }
}

}  // namespace rendezvous::dds
