#include "ros2/mcap_writer.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <limits>

#include "common/atomic_file.h"
#include "common/input_error.h"

namespace rendezvous::ros2 {
namespace {

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr char kMagic[] = "\x89MCAP0\r\n";

// Little-endian fields, as MCAP lays them out.
class Bytes {
 public:
  explicit Bytes(std::vector<std::uint8_t>& out) : out_(out) {}
  Bytes& U8(std::uint8_t value) { return Put(value, 1); }
  Bytes& U16(std::uint16_t value) { return Put(value, 2); }
  Bytes& U32(std::uint32_t value) { return Put(value, 4); }
  Bytes& U64(std::uint64_t value) { return Put(value, 8); }
  Bytes& Raw(const void* data, std::size_t size) {
    const auto* begin = static_cast<const std::uint8_t*>(data);
    out_.insert(out_.end(), begin, begin + size);
    return *this;
  }
  Bytes& String(const std::string& text) { return U32(static_cast<std::uint32_t>(text.size())).Raw(text.data(), text.size()); }
  Bytes& StringMap(const std::map<std::string, std::string>& map) {
    std::vector<std::uint8_t> entries;
    Bytes inner(entries);
    for (const auto& [key, value] : map) inner.String(key).String(value);
    return U32(static_cast<std::uint32_t>(entries.size())).Raw(entries.data(), entries.size());
  }

 private:
  Bytes& Put(std::uint64_t value, int size) {
    for (int i = 0; i < size; ++i) out_.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
    return *this;
  }
  std::vector<std::uint8_t>& out_;
};

// A record: opcode, content length, content.
std::vector<std::uint8_t> Record(Opcode opcode, const std::vector<std::uint8_t>& content) {
  std::vector<std::uint8_t> record;
  record.reserve(content.size() + 9);
  Bytes(record).U8(opcode).U64(content.size()).Raw(content.data(), content.size());
  return record;
}

// CRC-32 (zlib's) of `bytes`, continuing `crc` (kCrcStart for a new one).
constexpr std::uint32_t kCrcStart = 0;
std::uint32_t Crc32(std::uint32_t crc, const std::vector<std::uint8_t>& bytes) {
  return static_cast<std::uint32_t>(::crc32(crc, bytes.data(), static_cast<uInt>(bytes.size())));
}

}  // namespace

McapWriter::McapWriter(const std::string& path, McapOptions options)
    : path_(path), temporary_(TemporaryPathFor(path)), options_(std::move(options)) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (file_ == nullptr) throw InputError(path_ + ": cannot write file");
  data_crc_ = kCrcStart;
  Emit(std::vector<std::uint8_t>(kMagic, kMagic + 8));
  std::vector<std::uint8_t> header;
  Bytes(header).String(options_.profile).String(options_.library);
  Emit(Record(kHeader, header));
}

McapWriter::~McapWriter() {
  if (file_ == nullptr) return;
  std::fclose(file_);
  std::remove(temporary_.c_str());
}

void McapWriter::Emit(const std::vector<std::uint8_t>& bytes) {
  data_crc_ = Crc32(data_crc_, bytes);
  failed_ |= std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size();
  offset_ += bytes.size();
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  std::vector<std::uint8_t> content;
  Bytes(content).U16(id).String(name).String(encoding).String(data);
  schemas_.push_back(Record(kSchema, content));
  chunk_.insert(chunk_.end(), schemas_.back().begin(), schemas_.back().end());
  return id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  std::vector<std::uint8_t> content;
  Bytes(content).U16(id).U16(schema_id).String(topic).String(message_encoding).StringMap(metadata);
  channels_.push_back(Record(kChannel, content));
  chunk_.insert(chunk_.end(), channels_.back().begin(), channels_.back().end());
  channel_message_counts_[id];
  return id;
}

void McapWriter::Write(std::uint16_t channel_id, std::uint64_t time_ns, const std::vector<std::uint8_t>& data) {
  const bool first_in_chunk = chunk_messages_.empty();
  chunk_messages_[channel_id].emplace_back(time_ns, chunk_.size());
  chunk_start_ns_ = first_in_chunk ? time_ns : std::min(chunk_start_ns_, time_ns);
  chunk_end_ns_ = first_in_chunk ? time_ns : std::max(chunk_end_ns_, time_ns);
  start_ns_ = message_count_ == 0 ? time_ns : std::min(start_ns_, time_ns);
  end_ns_ = message_count_ == 0 ? time_ns : std::max(end_ns_, time_ns);
  ++message_count_;
  ++channel_message_counts_[channel_id];
  static constexpr std::uint32_t kSequence = 0;
  Bytes(chunk_)
      .U8(kMessage)
      .U64(2 + 4 + 8 + 8 + data.size())
      .U16(channel_id)
      .U32(kSequence)
      .U64(time_ns)
      .U64(time_ns)
      .Raw(data.data(), data.size());
  if (chunk_.size() >= options_.chunk_bytes) FlushChunk();
}

void McapWriter::FlushChunk() {
  if (chunk_.empty()) return;
  std::string compression;
  std::vector<std::uint8_t> stored;
  if (options_.zstd_level > 0) {
    stored.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t size = ZSTD_compress(stored.data(), stored.size(), chunk_.data(), chunk_.size(), options_.zstd_level);
    if (!ZSTD_isError(size) && size < chunk_.size()) {
      stored.resize(size);
      compression = "zstd";
    }
  }
  if (compression.empty()) stored = chunk_;

  ChunkIndex index;
  index.start_ns = chunk_start_ns_;
  index.end_ns = chunk_end_ns_;
  index.offset = offset_;
  index.compression = compression;
  index.compressed_bytes = stored.size();
  index.uncompressed_bytes = chunk_.size();
  std::vector<std::uint8_t> content;
  Bytes(content)
      .U64(chunk_start_ns_)
      .U64(chunk_end_ns_)
      .U64(chunk_.size())
      .U32(Crc32(kCrcStart, chunk_))
      .String(compression)
      .U64(stored.size())
      .Raw(stored.data(), stored.size());
  Emit(Record(kChunk, content));
  index.length = offset_ - index.offset;

  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, messages] : chunk_messages_) {
    index.message_index_offsets[channel] = offset_;
    std::vector<std::uint8_t> entries;
    Bytes(entries).U16(channel).U32(static_cast<std::uint32_t>(messages.size() * 16));
    for (const auto& [time_ns, offset] : messages) Bytes(entries).U64(time_ns).U64(offset);
    Emit(Record(kMessageIndex, entries));
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_messages_.clear();
}

void McapWriter::Close() {
  if (file_ == nullptr) throw InputError(path_ + ": cannot write file (already closed)");
  FlushChunk();
  std::vector<std::uint8_t> data_end;
  Bytes(data_end).U32(data_crc_);
  Emit(Record(kDataEnd, data_end));

  // The summary: groups of records, each found through a summary offset.
  const std::uint64_t summary_start = offset_;
  std::vector<std::uint8_t> summary, offsets;
  auto group = [&](Opcode opcode, const std::vector<std::vector<std::uint8_t>>& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& record : records) summary.insert(summary.end(), record.begin(), record.end());
    std::vector<std::uint8_t> content;
    Bytes(content).U8(opcode).U64(start).U64(summary_start + summary.size() - start);
    const std::vector<std::uint8_t> record = Record(kSummaryOffset, content);
    offsets.insert(offsets.end(), record.begin(), record.end());
  };
  group(kSchema, schemas_);
  group(kChannel, channels_);
  std::vector<std::uint8_t> statistics;
  Bytes stats(statistics);
  stats.U64(message_count_)
      .U16(static_cast<std::uint16_t>(schemas_.size()))
      .U32(static_cast<std::uint32_t>(channels_.size()))
      .U32(0)
      .U32(0)
      .U32(static_cast<std::uint32_t>(chunk_indexes_.size()))
      .U64(start_ns_)
      .U64(end_ns_)
      .U32(static_cast<std::uint32_t>(channel_message_counts_.size() * 10));
  for (const auto& [channel, count] : channel_message_counts_) stats.U16(channel).U64(count);
  group(kStatistics, {Record(kStatistics, statistics)});
  std::vector<std::vector<std::uint8_t>> chunk_index_records;
  for (const ChunkIndex& index : chunk_indexes_) {
    std::vector<std::uint8_t> content;
    Bytes record(content);
    record.U64(index.start_ns).U64(index.end_ns).U64(index.offset).U64(index.length);
    record.U32(static_cast<std::uint32_t>(index.message_index_offsets.size() * 10));
    for (const auto& [channel, offset] : index.message_index_offsets) record.U16(channel).U64(offset);
    record.U64(index.message_index_length)
        .String(index.compression)
        .U64(index.compressed_bytes)
        .U64(index.uncompressed_bytes);
    chunk_index_records.push_back(Record(kChunkIndex, content));
  }
  group(kChunkIndex, chunk_index_records);
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  summary.insert(summary.end(), offsets.begin(), offsets.end());

  std::vector<std::uint8_t> footer;
  Bytes(footer).U8(kFooter).U64(20).U64(summary_start).U64(summary_offset_start);
  Bytes(footer).U32(Crc32(Crc32(kCrcStart, summary), footer));
  footer.insert(footer.end(), kMagic, kMagic + 8);
  Emit(summary);
  Emit(footer);

  failed_ |= std::fclose(file_) != 0;
  file_ = nullptr;
  std::error_code error;
  if (!failed_) std::filesystem::rename(temporary_, path_, error);
  if (failed_ || error) {
    std::remove(temporary_.c_str());
    throw InputError(path_ + ": cannot write file");
  }
}

}  // namespace rendezvous::ros2
