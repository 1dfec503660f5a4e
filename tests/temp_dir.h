// A fresh directory under /tmp for a test's files, removed with everything
// in it at scope exit.
#pragma once

#include <doctest/doctest.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rendezvous::testing {

class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/rendezvous_test.XXXXXX";
    const char* made = mkdtemp(pattern);
    REQUIRE(made != nullptr);
    path_ = made;
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }

  std::string File(const std::string& name) const { return (path_ / name).string(); }

  std::string Write(const std::string& name, const std::string& contents) const {
    const std::string path = File(name);
    std::ofstream(path, std::ios::binary) << contents;
    return path;
  }

  // Names of the entries in `directory` (default: this one), sorted.
  std::vector<std::string> Entries(const std::string& directory = "") const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(directory.empty() ? path_.string() : directory)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace rendezvous::testing
