// A test case that cannot run on this machine says so instead of passing:
// under ctest (which sets RENDEZVOUS_SKIP_EXIT_CODE and treats that exit
// code as "Skipped", tests/CMakeLists.txt) the process ends with it; run
// directly, the binary prints a warning and goes on with the other cases.
#pragma once

#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace rendezvous::testing {

inline void Skip(const std::string& why) {
  if (const char* code = std::getenv("RENDEZVOUS_SKIP_EXIT_CODE")) {
    std::printf("SKIPPED: %s\n", why.c_str());
    std::fflush(stdout);
    std::_Exit(std::atoi(code));
  }
  MESSAGE("SKIPPED: " << why);
}

}  // namespace rendezvous::testing
