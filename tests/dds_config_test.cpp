// Which Cyclone DDS configurations the project runs with (transport/dds.h):
// the shipped one, or a user's own that binds loopback only.
#include <doctest/doctest.h>

#include <cstdlib>

#include "tests/cli_runner.h"
#include "tests/temp_dir.h"
#include "transport/dds.h"

namespace rendezvous {
namespace {

const char* const kLoopback = R"(<CycloneDDS><Domain Id="any"><General><Interfaces>
  <NetworkInterface name="lo" multicast="false"/></Interfaces></General>
  <Discovery><Peers><Peer address="127.0.0.1"/><Peer address='localhost:7410'/></Peers></Discovery></Domain></CycloneDDS>)";

TEST_CASE("dds config: loopback-only configurations pass, anything that could leave the host is named") {
  CHECK(dds::LoopbackProblem(testing::ReadFile(RENDEZVOUS_SOURCE_DIR "/config/cyclonedds-loopback.xml")) == "");
  CHECK(dds::LoopbackProblem(kLoopback) == "");
  // The launcher's limit on a team is the shipped config's.
  CHECK(testing::Contains(testing::ReadFile(RENDEZVOUS_SOURCE_DIR "/config/cyclonedds-loopback.xml"),
                          "<MaxAutoParticipantIndex>" + std::to_string(dds::kShippedConfigParticipants) +
                              "</MaxAutoParticipantIndex>"));
  CHECK(dds::LoopbackProblem(R"(<Domain><General><Interfaces><NetworkInterface address="127.0.0.1"/>)"
                             R"(</Interfaces></General></Domain>)") == "");
  CHECK(dds::LoopbackProblem("<Domain><General><NetworkInterfaceAddress>127.0.0.1</NetworkInterfaceAddress>"
                             "</General></Domain>") == "");
  CHECK(dds::LoopbackProblem("<Domain><General/></Domain>").find("names no <NetworkInterface>") != std::string::npos);
  CHECK(dds::LoopbackProblem(R"(<Domain><General><Interfaces><NetworkInterface name="eth0"/></Interfaces></General>)"
                             R"(</Domain>)")
            .find("eth0") != std::string::npos);
  CHECK(dds::LoopbackProblem(R"(<Domain><General><Interfaces><NetworkInterface autodetermine="true"/>)"
                             R"(</Interfaces></General></Domain>)")
            .find("not loopback") != std::string::npos);
  CHECK(dds::LoopbackProblem(R"(<Domain><General><Interfaces><NetworkInterface name="lo"/></Interfaces></General>)"
                             R"(<Discovery><Peers><Peer address="10.0.0.2"/></Peers></Discovery></Domain>)")
            .find("peer '10.0.0.2'") != std::string::npos);
  CHECK(dds::LoopbackProblem("<Domain><General><NetworkInterfaceAddress>lo,192.168.1.4</NetworkInterfaceAddress>"
                             "</General></Domain>")
            .find("192.168.1.4") != std::string::npos);
  // An interface mentioned only in a comment does not count.
  CHECK(dds::LoopbackProblem("<Domain><!-- <NetworkInterface name=\"lo\"/> --></Domain>").find("names no") !=
        std::string::npos);
  // One loopback domain does not excuse another.
  CHECK(!dds::LoopbackProblem(std::string(kLoopback) + "<Domain Id=\"3\"><General/></Domain>").empty());
}

TEST_CASE("dds config: a user's loopback CYCLONEDDS_URI is kept, another refused with the reason") {
  testing::TempDir directory;
  const std::string mine = directory.Write("mine.xml", kLoopback);
  const std::string wide = directory.Write("wide.xml", "<CycloneDDS><Domain><General/></Domain></CycloneDDS>");
  const char* saved = std::getenv("CYCLONEDDS_URI");
  const std::string previous = saved ? saved : "";
  setenv("CYCLONEDDS_URI", ("file://" + mine).c_str(), 1);
  CHECK(dds::RequireLoopbackConfig() == "file://" + mine);
  CHECK(std::string(std::getenv("CYCLONEDDS_URI")) == "file://" + mine);
  setenv("CYCLONEDDS_URI", (mine + "," + wide).c_str(), 1);
  CHECK_THROWS_WITH_AS(dds::RequireLoopbackConfig(), doctest::Contains("names no <NetworkInterface>"), dds::DdsError);
  setenv("CYCLONEDDS_URI", kLoopback, 1);  // Inline XML, as Cyclone takes it.
  CHECK(dds::RequireLoopbackConfig() == kLoopback);
  unsetenv("CYCLONEDDS_URI");
  CHECK(dds::RequireLoopbackConfig().find("config/cyclonedds-loopback.xml") != std::string::npos);
  CHECK(dds::IsShippedLoopbackConfig(dds::RequireLoopbackConfig()));
  CHECK_FALSE(dds::IsShippedLoopbackConfig(kLoopback));
  if (!previous.empty()) setenv("CYCLONEDDS_URI", previous.c_str(), 1);
}

}  // namespace
}  // namespace rendezvous
