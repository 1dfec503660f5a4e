// Writes a whole file or nothing: the content goes to a temporary file in
// the same directory, which is renamed over the target only when complete.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <unistd.h>

#include "common/input_error.h"

namespace rendezvous {

// `write` receives the temporary path and must create it; throws InputError.
inline void WriteAtomically(const std::string& path,
                            const std::function<bool(const std::string& temporary)>& write) {
  // Same directory (rename stays atomic) and same extension (encoders that
  // pick the format by extension still work).
  const std::filesystem::path target(path);
  const std::string temporary =
      (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) +
                               target.extension().string()))
          .string();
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

inline void WriteTextAtomically(const std::string& path, const std::string& content) {
  WriteAtomically(path, [&content](const std::string& temporary) {
    std::ofstream file(temporary, std::ios::binary);
    file << content;
    file.close();
    return static_cast<bool>(file);
  });
}

}  // namespace rendezvous
