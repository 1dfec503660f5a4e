// Fuzz target: a teammate's map snapshot as it arrives over DDS
// (rendezvous_msg_OccupancyGrid), through the checks an agent makes
// (wire::CheckMapSize, then wire::MapFromWire). The input fills the
// sample: width, height (u32 each), resolution (f32), origin x, y and
// orientation z, w (f64 each), an encoding selector byte ("zlib", "raw",
// or the next bytes up to a NUL), then the data. Bad input must be a
// WireError, nothing else.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "rendezvous.h"
#include "transport/wire.h"

namespace {

struct Reader {
  const std::uint8_t* data;
  std::size_t size;
  template <typename T>
  T Next() {
    T value{};
    const std::size_t count = std::min(sizeof(T), size);
    std::memcpy(&value, data, count);
    data += count;
    size -= count;
    return value;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rendezvous;
  Reader in{data, size};
  rendezvous_msg_OccupancyGrid grid{};
  char frame[] = "robot_1/map";
  grid.robot_id = 1;
  grid.header.frame_id = frame;
  grid.epoch = 3;
  grid.info.width = in.Next<std::uint32_t>();
  grid.info.height = in.Next<std::uint32_t>();
  grid.info.resolution = in.Next<float>();
  grid.info.origin.position.x = in.Next<double>();
  grid.info.origin.position.y = in.Next<double>();
  grid.info.origin.orientation.z = in.Next<double>();
  grid.info.origin.orientation.w = in.Next<double>();
  std::string encoding;
  switch (in.Next<std::uint8_t>() % 3) {
    case 0: encoding = "zlib"; break;
    case 1: encoding = "raw"; break;
    default:
      while (in.size > 0 && *in.data != 0) encoding.push_back(static_cast<char>(in.Next<std::uint8_t>()));
      in.Next<std::uint8_t>();
  }
  grid.encoding = encoding.data();
  std::vector<std::uint8_t> bytes(in.data, in.data + in.size);
  grid.data = {static_cast<std::uint32_t>(bytes.size()), static_cast<std::uint32_t>(bytes.size()),
               bytes.empty() ? nullptr : bytes.data(), false};
  wire::TeamBounds bounds{4, 7200.0};
  bounds.max_map_cells = wire::MaxMapCells(120.0, 8.0, 0.05);
  try {
    wire::CheckMapSize(grid, bounds);
    wire::MapFromWire(grid, OccupancyMapOptions{});
  } catch (const wire::WireError&) {
  }
  return 0;
}
