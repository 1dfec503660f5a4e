// Fuzz target: a ROS map as `map describe` and every run load it. The
// input is the YAML text, a NUL byte, then the image file's bytes (the
// image is written as map.pgm beside the YAML, whatever the YAML names).
// Bad input must be an InputError, nothing else: no crash, no other
// exception (bad_alloc included: sizes are checked before allocating).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/input_error.h"
#include "simulator/world/map_io.h"

namespace {

const std::filesystem::path& Directory() {
  static const std::filesystem::path directory = [] {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("rendezvous-fuzz-map-" + std::to_string(getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return directory;
}

void Write(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t split = input.find('\0');
  Write(Directory() / "map.yaml", input.substr(0, split));
  Write(Directory() / "map.pgm", split == std::string::npos ? std::string() : input.substr(split + 1));
  try {
    rendezvous::LoadRosMap((Directory() / "map.yaml").string());
  } catch (const rendezvous::InputError&) {
  }
  return 0;
}
