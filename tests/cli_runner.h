// Running the built executables from tests: through /bin/sh, with stdout
// and stderr captured.
#pragma once

#include <doctest/doctest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#ifndef RENDEZVOUS_BINARY
#error "RENDEZVOUS_BINARY must name the built rendezvous executable"
#endif

namespace rendezvous::testing {

inline std::string ReadFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

inline std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

struct CliResult {
  int exit_code = -1;  // -1 when the process did not exit normally.
  std::string out;
  std::string err;
};

// Runs `command` through /bin/sh, capturing both streams.
inline CliResult RunShell(std::string command) {
  char err_pattern[] = "/tmp/cli_test_stderr.XXXXXX";
  const int err_fd = mkstemp(err_pattern);
  REQUIRE(err_fd >= 0);
  close(err_fd);
  command = "{ " + command + "; } 2>" + ShellQuote(err_pattern) + " </dev/null";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  size_t count = 0;
  while ((count = fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, count);
  const int status = pclose(pipe);
  if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  result.err = ReadFile(err_pattern);
  unlink(err_pattern);
  return result;
}

// Runs the rendezvous binary with `args`.
inline CliResult RunCli(const std::vector<std::string>& args) {
  std::string command = ShellQuote(RENDEZVOUS_BINARY);
  for (const std::string& arg : args) command += " " + ShellQuote(arg);
  return RunShell(command);
}

inline bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Exit code 2 and exactly one stderr line, "rendezvous: error: ...", that
// contains every one of `parts`.
inline void CheckInputError(const CliResult& result, const std::vector<std::string>& parts) {
  INFO("stderr: " << result.err);
  INFO("stdout: " << result.out);
  CHECK(result.exit_code == 2);
  CHECK(result.err.rfind("rendezvous: error: ", 0) == 0);
  CHECK(std::count(result.err.begin(), result.err.end(), '\n') == 1);
  CHECK((!result.err.empty() && result.err.back() == '\n'));
  for (const std::string& part : parts) {
    CAPTURE(part);
    CHECK(Contains(result.err, part));
  }
}

}  // namespace rendezvous::testing
