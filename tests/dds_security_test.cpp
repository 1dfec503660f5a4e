// DDS Security (transport/dds_security.h): the documents say what each
// process may do, the credentials are private and go with the deployment,
// and Cyclone DDS enforces the permissions on a secured participant.
#include "transport/dds_security.h"

#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "rendezvous.h"
#include "tests/temp_dir.h"
#include "transport/dds.h"
#include "transport/topics.h"
#include "transport/wire.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The <publish> elements of a permissions document.
std::string Publishing(const std::string& xml) {
  std::string published;
  for (size_t at = xml.find("<publish>"); at != std::string::npos; at = xml.find("<publish>", at + 1)) {
    published += xml.substr(at, xml.find("</publish>", at) - at);
  }
  return published;
}

TEST_CASE("dds security: each process may publish its own topics only, an observer none") {
  const auto permissions = [](const std::string& role) {
    return dds::PermissionsXml(role, 7, "unit", 3, "2026-01-01T00:00:00", "2027-01-01T00:00:00");
  };
  const std::string agent = permissions(dds::AgentRole(1));
  CHECK(Contains(agent, "<subject_name>" + dds::SubjectOf("agent_1") + "</subject_name>"));
  CHECK(Contains(agent, "<id>7</id>"));
  CHECK(Contains(agent, "<default>DENY</default>"));
  const std::string agent_writes = Publishing(agent);
  for (const std::string topic : {"pose", "scan", "election", "map", "trace", "status", "plan", "frontiers", "cmd_vel"}) {
    CHECK(Contains(agent_writes, "<topic>robot_1/" + topic + "</topic>"));
  }
  CHECK(Contains(agent_writes, "<partition>unit/robot_1</partition>"));
  CHECK_FALSE(Contains(agent_writes, "robot_0"));
  CHECK_FALSE(Contains(agent_writes, "robot_*"));
  CHECK_FALSE(Contains(agent_writes, "clock"));
  CHECK_FALSE(Contains(agent_writes, "link_state"));
  CHECK_FALSE(Contains(agent_writes, "odom"));

  const std::string sim_writes = Publishing(permissions(dds::SimRole()));
  for (const std::string topic : {"clock", "link_state", "run_status", "robot_0/odom", "robot_2/scan"}) {
    CHECK(Contains(sim_writes, "<topic>" + topic + "</topic>"));
  }
  CHECK_FALSE(Contains(sim_writes, "/status</topic>"));
  CHECK_FALSE(Contains(sim_writes, "robot_3"));
  CHECK_FALSE(Contains(sim_writes, "cmd_vel"));
  CHECK_FALSE(Contains(sim_writes, "unit/robot_"));

  CHECK(Publishing(permissions(dds::ObserverRole())).empty());
  const std::string governance = dds::GovernanceXml(7);
  CHECK(Contains(governance, "<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"));
  CHECK(Contains(governance, "<enable_write_access_control>true</enable_write_access_control>"));
  CHECK(Contains(governance, "<data_protection_kind>ENCRYPT</data_protection_kind>"));
}

TEST_CASE("dds security: a deployment's credentials are private, enforced by DDS, and go with it") {
  testing::TempDir dir;
  std::string directory;
  {
    const dds::DeploymentCredentials credentials(9, "unit", 2, dir.File(""));
    directory = credentials.directory();
    CHECK((fs::status(directory).permissions() & fs::perms::all) == fs::perms::owner_all);
    for (const std::string role : {"sim", "observer", "agent_0", "agent_1"}) {
      const dds::SecurityFiles files = dds::SecurityFilesIn(directory, role);
      for (const std::string& file : {files.ca, files.certificate, files.private_key, files.governance, files.permissions}) {
        CAPTURE(file);
        CHECK(fs::is_regular_file(file));
      }
    }
    CHECK_FALSE(fs::exists(dds::SecurityFilesIn(directory, "agent_2").certificate));

    // Agent 1's identity: its own status, yes; robot 0's, or the clock, no.
    const dds::SecurityFiles agent = dds::SecurityFilesIn(directory, dds::AgentRole(1));
    dds::Participant participant(9, &agent);
    CHECK_NOTHROW(dds::Writer<rendezvous_msg_AgentStatus>(participant, dds::RobotTopic(1, "status"),
                                                          &rendezvous_msg_AgentStatus_desc,
                                                          dds::RobotPartition("unit", 1), dds::kStreamQos));
    CHECK_THROWS_AS(dds::Writer<rendezvous_msg_AgentStatus>(participant, dds::RobotTopic(0, "status"),
                                                            &rendezvous_msg_AgentStatus_desc,
                                                            dds::RobotPartition("unit", 0), dds::kStreamQos),
                    dds::DdsError);
    // Its own topic name in another robot's partition is no better.
    CHECK_THROWS_AS(dds::Writer<rendezvous_msg_AgentStatus>(participant, dds::RobotTopic(1, "status"),
                                                            &rendezvous_msg_AgentStatus_desc,
                                                            dds::RobotPartition("unit", 0), dds::kStreamQos),
                    dds::DdsError);
    CHECK_THROWS_AS(dds::Writer<rendezvous_msg_Clock>(participant, "clock", &rendezvous_msg_Clock_desc,
                                                      dds::SimPartition("unit"), dds::kStreamQos),
                    dds::DdsError);
    CHECK_NOTHROW(dds::Reader<rendezvous_msg_Clock>(participant, "clock", &rendezvous_msg_Clock_desc,
                                                    dds::SimPartition("unit"), dds::kStreamQos));

    // The observer reads and writes nothing.
    const dds::SecurityFiles observer = dds::SecurityFilesIn(directory, dds::ObserverRole());
    dds::Participant watcher(9, &observer);
    CHECK_NOTHROW(dds::Reader<rendezvous_msg_AgentStatus>(watcher, dds::RobotTopic(0, "status"),
                                                          &rendezvous_msg_AgentStatus_desc,
                                                          dds::RobotPartition("unit", 0), dds::kStreamQos));
    CHECK_THROWS_AS(dds::Writer<rendezvous_msg_AgentStatus>(watcher, dds::RobotTopic(0, "status"),
                                                            &rendezvous_msg_AgentStatus_desc,
                                                            dds::RobotPartition("unit", 0), dds::kStreamQos),
                    dds::DdsError);
  }
  CHECK_FALSE(fs::exists(directory));
}

TEST_CASE("dds security: credentials a dead launcher left behind are removed by the next") {
  testing::TempDir dir;
  // A pid no process has: one of a child that has been reaped.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  const std::string stale = dir.File("rendezvous-credentials-" + std::to_string(child) + "-abcdef");
  const std::string alive = dir.File("rendezvous-credentials-" + std::to_string(getppid()) + "-abcdef");
  fs::create_directories(stale);
  fs::create_directories(alive);
  const dds::DeploymentCredentials credentials(9, "unit", 1, dir.File(""));
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(alive));
  CHECK(fs::path(credentials.directory()).filename().string().rfind(
            "rendezvous-credentials-" + std::to_string(getpid()) + "-", 0) == 0);
}

TEST_CASE("dds security: a missing credential is an error naming the file") {
  testing::TempDir dir;
  const dds::SecurityFiles files = dds::SecurityFilesIn(dir.File("nowhere"), dds::AgentRole(0));
  CHECK_THROWS_WITH_AS(dds::Participant(9, &files), doctest::Contains((files.ca + ": no such file").c_str()), dds::DdsError);
}

}  // namespace
}  // namespace rendezvous
