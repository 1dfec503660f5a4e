// The launcher's children: started with posix_spawn (the launcher never
// touches DDS, so no process is forked after DDS init), reaped, stopped.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rendezvous {

class ProcessGroup {
 public:
  struct Child {
    std::string name;
    pid_t pid = -1;
    bool running = false;
    int exit_code = 0;      // When it exited normally.
    int signal_number = 0;  // When a signal ended it.
    bool killed_on_purpose = false;
    std::optional<double> kill_after_s;  // Fault injection, from the run's start.
    std::vector<std::string> arguments;  // As started.
    int pass_fd = -1;                    // Given again as its fd 3 when it is started again.
    int restarts = 0;
  };

  ProcessGroup() = default;
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;
  // Whatever still runs gets SIGTERM, then SIGKILL.
  ~ProcessGroup() { ShutDown(); }

  // Starts `arguments` (argv[0] a path) with this process's environment; with
  // `pass_fd` >= 0 the child gets that descriptor as its fd 3 (kept open by
  // the caller while the child may be started again). Throws InputError
  // when it cannot start.
  Child& Start(const std::string& name, const std::vector<std::string>& arguments, int pass_fd = -1);
  // For the time when every child should run (before a run starts): each
  // child that has ended with exit code `code` is started again, at most
  // `times` times, with `why` on stderr. False, with the child's fate on
  // stderr, when one has ended otherwise or `times` times already.
  bool RestartEndedWith(int code, int times, const std::string& why);
  // Records the children that have ended.
  void Reap();
  bool AnyRunning() const;
  void Signal(int signal_number);
  // Reaps until none runs or `seconds` have passed.
  void WaitAll(double seconds);
  // SIGTERM, 5 s, SIGKILL, 5 s.
  void ShutDown();
  // SIGKILL to each child whose kill_after_s has come, `elapsed_s` into the run.
  void InjectKills(double elapsed_s);

  std::vector<Child>& children() { return children_; }
  // Each child's fate for result.json; reports to stderr, and returns
  // false, when one failed (ended other than by exit 0 or a planned kill).
  bool Fates(nlohmann::json* processes) const;

 private:
  // Starts an ended child again with its arguments and descriptor, and
  // counts it in `restarts`.
  void Restart(Child& child);

  std::vector<Child> children_;
};

// This executable's path (/proc/self/exe).
std::string SelfExecutable();

}  // namespace rendezvous
