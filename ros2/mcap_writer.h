// Writes an MCAP file (https://mcap.dev/spec, format version 0): what
// Foxglove and rosbag2's MCAP storage open. Messages go into chunks,
// compressed with zstd when that makes them smaller, each followed by its
// message indexes; the summary holds the schemas, channels, statistics and
// chunk indexes, with summary offsets, so readers can seek by time and
// topic. Records are written in the order they are added.
//
// Nothing is half-written: the file is written under a temporary name in
// the same directory and renamed into place by Close; a writer destroyed
// without Close (an exception, an interrupted run) removes it.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace rendezvous::ros2 {

struct McapOptions {
  std::string profile = "ros2";                // The header's profile.
  std::string library = "rendezvous";          // The header's library.
  std::size_t chunk_bytes = 4 << 20;           // A chunk is closed once its records reach this size.
  int zstd_level = 3;                          // 0: chunks stored uncompressed.
};

class McapWriter {
 public:
  // Opens the temporary file; throws InputError naming `path` when it cannot.
  explicit McapWriter(const std::string& path, McapOptions options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // A schema (`encoding` "ros2msg": `data` is the message definition); ids from 1.
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  // A channel on `topic` of schema `schema_id`; ids from 0.
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  // One message on `channel_id`, logged and published at `time_ns`.
  void Write(std::uint16_t channel_id, std::uint64_t time_ns, const std::vector<std::uint8_t>& data);

  // Writes the last chunk, the summary and the footer and renames the file
  // into place; throws InputError naming the path when a write failed.
  void Close();

  const std::string& path() const { return path_; }
  std::uint64_t message_count() const { return message_count_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length;
    std::string compression;
    std::uint64_t compressed_bytes, uncompressed_bytes;
  };
  void Emit(const std::vector<std::uint8_t>& bytes);  // To the file (data section CRC).
  void FlushChunk();

  const std::string path_, temporary_;
  const McapOptions options_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<std::vector<std::uint8_t>> schemas_, channels_;  // Their records, repeated in the summary.
  // The open chunk: its records, message indexes (log time, offset) per channel, time span.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<ChunkIndex> chunk_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts_;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
};

}  // namespace rendezvous::ros2
