// Writes a whole file or nothing: the content goes to a temporary file in
// the same directory, which is renamed over the target only when complete.
#pragma once

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>

#include "common/input_error.h"

namespace rendezvous {

// Where `path` is written before it is renamed into place: the same
// directory (rename stays atomic) and the same extension (encoders that pick
// the format by extension still work), named for this process
// (RemoveStaleTemporaries finds those of processes that died).
inline std::string TemporaryPathFor(const std::string& path) {
  const std::filesystem::path target(path);
  return (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) +
                                  target.extension().string()))
      .string();
}

// `write` receives the temporary path and must create it; throws InputError.
inline void WriteAtomically(const std::string& path,
                            const std::function<bool(const std::string& temporary)>& write) {
  const std::string temporary = TemporaryPathFor(path);
  bool written = false;
  try {
    written = write(temporary);
  } catch (...) {
    std::remove(temporary.c_str());
    throw;
  }
  std::error_code error;
  if (written) std::filesystem::rename(temporary, path, error);
  if (!written || error) {
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot write file");
  }
}

// Removes the temporary files WriteAtomically left in `directory` (not
// recursive) when a process was killed while writing: those whose process
// is gone. Returns how many.
inline int RemoveStaleTemporaries(const std::string& directory) {
  int removed = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    const size_t tmp = name.rfind(".tmp");
    if (name.empty() || name[0] != '.' || tmp == std::string::npos || tmp == 0) continue;
    size_t end = tmp + 4;
    while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end]))) ++end;
    const bool extension_follows = end == name.size() || name[end] == '.';
    if (end == tmp + 4 || end - (tmp + 4) > 10 || !extension_follows) continue;
    const long long pid = std::stoll(name.substr(tmp + 4, end - tmp - 4));
    if (pid <= 0 || pid > 2147483647) continue;
    if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // Still being written.
    removed += std::filesystem::remove(entry.path(), error);
  }
  return removed;
}

inline void WriteTextAtomically(const std::string& path, const std::string& content) {
  WriteAtomically(path, [&content](const std::string& temporary) {
    std::ofstream file(temporary, std::ios::binary);
    file << content;
    file.close();
    return static_cast<bool>(file);
  });
}

// Creates the output directory `directory` (an --out) if needed; returns
// whether this call created it. Throws InputError when it exists as a file
// or cannot be created.
inline bool PrepareOutputDirectory(const std::string& directory) {
  std::error_code error;
  if (std::filesystem::is_directory(directory, error)) return false;
  if (std::filesystem::exists(directory, error)) throw InputError(directory + ": --out exists and is not a directory");
  if (!std::filesystem::create_directories(directory, error) || error) {
    throw InputError(directory + ": --out cannot be created (" + error.message() + ")");
  }
  return true;
}

}  // namespace rendezvous
