// Serializes ROS 2 messages as rmw_cyclonedds and rmw_fastrtps put them on
// the wire and rosbag2 stores them: plain CDR (XCDR1), little-endian, after
// the 4-byte encapsulation header {0x00, 0x01, 0x00, 0x00}. Each primitive
// is aligned to its size (8 at most), counted from the end of the header;
// a string is its length with the terminating NUL, its bytes and the NUL; a
// sequence is its element count and its elements.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace rendezvous::ros2 {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "CdrWriter copies values in host order, which must be little-endian");

class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}

  template <typename T>
  void Write(T value) {
    static_assert(std::is_arithmetic_v<T>, "primitives only");
    Align(sizeof(T));
    Append(&value, sizeof(T));
  }
  void WriteBool(bool value) { Write<std::uint8_t>(value ? 1 : 0); }
  void WriteString(const std::string& text) {
    Write<std::uint32_t>(static_cast<std::uint32_t>(text.size() + 1));
    Append(text.data(), text.size());
    bytes_.push_back(0);
  }
  // A sequence's element count; the elements follow.
  void WriteCount(std::size_t count) { Write<std::uint32_t>(static_cast<std::uint32_t>(count)); }
  // A sequence of primitives, count and elements.
  template <typename T>
  void WriteSequence(const std::vector<T>& values) {
    WriteCount(values.size());
    if (values.empty()) return;
    Align(sizeof(T));
    Append(values.data(), values.size() * sizeof(T));
  }

  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t> Take() { return std::move(bytes_); }

 private:
  static constexpr std::size_t kHeader = 4;
  void Align(std::size_t size) {
    while ((bytes_.size() - kHeader) % size != 0) bytes_.push_back(0);
  }
  void Append(const void* data, std::size_t size) {
    const auto* begin = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), begin, begin + size);
  }

  std::vector<std::uint8_t> bytes_;
};

}  // namespace rendezvous::ros2
