// DDS Security for a deployment (OMG DDS Security 1.1 with Cyclone DDS's
// builtin plugins): the launcher makes a throw-away certificate authority,
// one identity per process, a governance document and a permissions
// document per process, both signed by that authority, in a private
// directory that goes with the deployment. Then every participant must
// authenticate, discovery, liveliness and every topic's data are encrypted,
// and each process may write only what it writes:
//  - the simulator ("sim"): clock, link_state, run_status and each robot's
//    odom and scan in <prefix>/sim; it reads cmd_vel there and status in
//    the robot partitions;
//  - agent N ("agent_N"): its own topics (robot_N/...) in <prefix>/robot_N
//    and its cmd_vel in <prefix>/sim; it reads what the simulator publishes
//    and its teammates' topics;
//  - an observer ("observer", tools): reads everything, writes nothing.
// A participant without these credentials (another program on the host)
// neither sees nor reaches the deployment.
#pragma once

#include <dds/dds.h>

#include <string>
#include <vector>

namespace rendezvous::dds {

// The roles a credentials directory holds identities for.
std::string SimRole();
std::string AgentRole(int robot);
std::string ObserverRole();

// Where a role's files are in a credentials directory.
struct SecurityFiles {
  std::string ca;           // Identity and permissions CA certificate (PEM).
  std::string certificate;  // The role's identity certificate, signed by the CA.
  std::string private_key;
  std::string governance;   // S/MIME-signed governance document.
  std::string permissions;  // S/MIME-signed permissions of the role.
};
SecurityFiles SecurityFilesIn(const std::string& directory, const std::string& role);

// Sets the security plugins and the role's files on a participant's QoS.
// Throws DdsError naming the file when one is missing.
void SetSecurityQos(dds_qos_t* qos, const SecurityFiles& files);

// The documents before signing (plain values, for tests): the governance
// of `domain`, and what `role` may publish and subscribe to.
std::string GovernanceXml(int domain);
std::string PermissionsXml(const std::string& role, int domain, const std::string& prefix, int robots,
                           const std::string& not_before, const std::string& not_after);
// The subject name of `role`'s certificate, as the permissions name it.
std::string SubjectOf(const std::string& role);

// A deployment's credentials, made with openssl in a new directory (mode
// 0700) under `parent` (empty: TMPDIR, else /tmp), named with this
// process's pid and removed when this goes; those left there by a process
// that is gone (a launcher killed with -9) are removed first.
// Throws DdsError (naming the openssl command) when they cannot be made.
class DeploymentCredentials {
 public:
  DeploymentCredentials(int domain, const std::string& prefix, int robots, const std::string& parent = "");
  ~DeploymentCredentials();
  DeploymentCredentials(const DeploymentCredentials&) = delete;
  DeploymentCredentials& operator=(const DeploymentCredentials&) = delete;
  const std::string& directory() const { return directory_; }

 private:
  void Make(int domain, const std::string& prefix, int robots);
  std::string directory_;
};

}  // namespace rendezvous::dds
