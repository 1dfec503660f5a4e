#include "deployment/process_group.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "common/input_error.h"

extern char** environ;

namespace rendezvous {

namespace {

pid_t Spawn(const std::vector<std::string>& arguments, int pass_fd) {
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (pass_fd >= 0) posix_spawn_file_actions_adddup2(&actions, pass_fd, 3);
  pid_t pid = -1;
  const int status = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (status != 0) throw InputError("launch: cannot start " + arguments[0] + ": " + std::strerror(status));
  return pid;
}

// "launch: NAME (pid P) exited with code C" or "... was ended by signal S".
void PrintFate(const ProcessGroup::Child& child, const char* tail) {
  std::fprintf(stderr, "launch: %s (pid %d) %s %d%s\n", child.name.c_str(), child.pid,
               child.signal_number ? "was ended by signal" : "exited with code",
               child.signal_number ? child.signal_number : child.exit_code, tail);
}

}  // namespace

ProcessGroup::Child& ProcessGroup::Start(const std::string& name, const std::vector<std::string>& arguments,
                                         int pass_fd) {
  Child child;
  child.name = name;
  child.pid = Spawn(arguments, pass_fd);
  child.running = true;
  child.arguments = arguments;
  child.pass_fd = pass_fd;
  children_.push_back(child);
  return children_.back();
}

void ProcessGroup::Restart(Child& child) {
  child.pid = Spawn(child.arguments, child.pass_fd);
  child.running = true;
  child.exit_code = 0;
  child.signal_number = 0;
  ++child.restarts;
}

bool ProcessGroup::RestartEndedWith(int code, int times, const std::string& why) {
  for (Child& child : children_) {
    if (child.running) continue;
    if (child.signal_number == 0 && child.exit_code == code && child.restarts < times) {
      std::fprintf(stderr, "launch: starting %s again (%d of %d): %s\n", child.name.c_str(), child.restarts + 1, times,
                   why.c_str());
      Restart(child);
      continue;
    }
    PrintFate(child, " before the run started; stopping");
    return false;
  }
  return true;
}

void ProcessGroup::Reap() {
  int status = 0;
  for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;) {
    for (Child& child : children_) {
      if (child.pid != pid) continue;
      child.running = false;
      if (WIFEXITED(status)) child.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) child.signal_number = WTERMSIG(status);
    }
  }
}

bool ProcessGroup::AnyRunning() const {
  return std::any_of(children_.begin(), children_.end(), [](const Child& child) { return child.running; });
}

void ProcessGroup::Signal(int signal_number) {
  for (Child& child : children_) {
    if (child.running) kill(child.pid, signal_number);
  }
}

void ProcessGroup::WaitAll(double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                std::chrono::duration<double>(seconds));
  while (std::chrono::steady_clock::now() < deadline && AnyRunning()) {
    Reap();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void ProcessGroup::ShutDown() {
  Reap();
  if (!AnyRunning()) return;
  Signal(SIGTERM);
  WaitAll(5.0);
  Signal(SIGKILL);
  WaitAll(5.0);
}

void ProcessGroup::InjectKills(double elapsed_s) {
  for (Child& child : children_) {
    if (child.running && child.kill_after_s && elapsed_s >= *child.kill_after_s && !child.killed_on_purpose) {
      std::fprintf(stderr, "launch: --kill: SIGKILL to %s (pid %d) %.1f s into the run\n", child.name.c_str(),
                   child.pid, elapsed_s);
      kill(child.pid, SIGKILL);
      child.killed_on_purpose = true;
    }
  }
}

bool ProcessGroup::Fates(nlohmann::json* processes) const {
  bool ok = true;
  *processes = nlohmann::json::array();
  for (const Child& child : children_) {
    if (!child.killed_on_purpose && (child.signal_number != 0 || child.exit_code != 0)) {
      ok = false;
      PrintFate(child, "");
    }
    processes->push_back({{"name", child.name}, {"pid", child.pid}, {"exit_code", child.exit_code},
                          {"signal", child.signal_number}, {"killed_by_launch", child.killed_on_purpose},
                          {"restarts", child.restarts}});
  }
  return ok;
}

std::string SelfExecutable() {
  std::error_code error;
  const std::filesystem::path path = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw InputError("launch: cannot find this executable (/proc/self/exe: " + error.message() + ")");
  return path.string();
}

}  // namespace rendezvous
