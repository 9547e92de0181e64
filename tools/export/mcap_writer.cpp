#include "tools/export/mcap_writer.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>

#include "rt/config_error.hpp"

namespace poise::mcap {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
// Record opcodes (the specification's table).
enum Op : uint8_t {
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
// A chunk is closed once its records pass this size: readers load a chunk at a time.
constexpr std::size_t kChunkBytes = 1 << 20;

// Little-endian fields, strings and byte arrays with uint32 length prefixes, as the
// specification's "Serialization" section has them.
struct Bytes {
  std::vector<uint8_t> b;
  template <typename T>
  void le(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void str(const std::string& s) {
    le(static_cast<uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
  void raw(const std::vector<uint8_t>& v) { b.insert(b.end(), v.begin(), v.end()); }
};

// <opcode><uint64 content length><content>
std::vector<uint8_t> record(Op op, const Bytes& content) {
  Bytes r;
  r.le(static_cast<uint8_t>(op));
  r.le(static_cast<uint64_t>(content.b.size()));
  r.raw(content.b);
  return r.b;
}

const std::array<uint32_t, 256>& crc_table() {
  static const std::array<uint32_t, 256> t = [] {
    std::array<uint32_t, 256> a{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      a[i] = c;
    }
    return a;
  }();
  return t;
}

}  // namespace

uint32_t crc32(uint32_t crc, const uint8_t* data, std::size_t n) {
  const auto& t = crc_table();
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = t[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

McapWriter::McapWriter(const std::string& path, const std::string& profile,
                       const std::string& library)
    : path_(path) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    throw ConfigError(path, "--mcap", "cannot write: " + std::string(std::strerror(errno)));
  }
  put(std::vector<uint8_t>(kMagic, kMagic + 8));
  Bytes h;
  h.str(profile);
  h.str(library);
  put(record(kHeader, h));
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const ConfigError&) {
  }
}

void McapWriter::put(const std::vector<uint8_t>& bytes) {
  if (file_ == nullptr) return;
  if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    failed_ = true;
  }
  offset_ += bytes.size();
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::string& data) {
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schemas_.push_back({id, name, encoding, data});
  Bytes s;
  s.le(id);
  s.str(name);
  s.str(encoding);
  s.str(data);  // bytes: uint32 length, then the definition
  put(record(kSchema, s));
  return id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding) {
  const auto id = static_cast<uint16_t>(channels_.size());
  channels_.push_back({id, schema_id, topic, message_encoding});
  Bytes c;
  c.le(id);
  c.le(schema_id);
  c.str(topic);
  c.str(message_encoding);
  c.le(static_cast<uint32_t>(0));  // metadata: an empty map
  put(record(kChannel, c));
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                               uint64_t publish_time_ns, const std::vector<uint8_t>& data) {
  Bytes m;
  m.le(channel_id);
  m.le(sequence);
  m.le(log_time_ns);
  m.le(publish_time_ns);
  m.raw(data);  // the rest of the record
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  const std::vector<uint8_t> r = record(kMessage, m);
  chunk_.insert(chunk_.end(), r.begin(), r.end());
  if (chunk_empty_ || log_time_ns < chunk_start_) chunk_start_ = log_time_ns;
  if (chunk_empty_ || log_time_ns > chunk_end_) chunk_end_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns < start_time_) start_time_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_time_) end_time_ = log_time_ns;
  chunk_empty_ = false;
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= kChunkBytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_empty_) return;
  ChunkIndex ci{};
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.chunk_offset = offset_;
  ci.size = chunk_.size();
  Bytes c;
  c.le(chunk_start_);
  c.le(chunk_end_);
  c.le(static_cast<uint64_t>(chunk_.size()));    // uncompressed size
  c.le(crc32(0, chunk_.data(), chunk_.size()));  // uncompressed CRC
  c.str("");                                     // no compression
  c.le(static_cast<uint64_t>(chunk_.size()));    // records: uint64 length
  c.raw(chunk_);
  const std::vector<uint8_t> chunk_record = record(kChunk, c);
  put(chunk_record);
  ci.chunk_length = chunk_record.size();
  const uint64_t index_start = offset_;
  for (auto& [channel, entries] : chunk_index_) {
    // The index is sorted by time (stable: equal times keep their order in the chunk).
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    ci.index_offsets.emplace_back(channel, offset_);
    Bytes x;
    x.le(channel);
    x.le(static_cast<uint32_t>(entries.size() * 16));  // array<tuple<u64, u64>>: byte length
    for (const auto& [t, off] : entries) {
      x.le(t);
      x.le(off);
    }
    put(record(kMessageIndex, x));
  }
  ci.index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  chunk_empty_ = true;
}

void McapWriter::close() {
  if (file_ == nullptr) return;
  flush_chunk();
  Bytes de;
  de.le(uint32_t{0});  // data-section CRC: 0 = not computed (the spec allows it)
  put(record(kDataEnd, de));

  // The summary: schemas, channels, statistics and chunk indexes, each a group that a summary
  // offset record points at; then the footer, whose CRC covers the summary and itself.
  const uint64_t summary_start = offset_;
  uint32_t summary_crc = 0;
  std::vector<std::pair<Op, std::pair<uint64_t, uint64_t>>> groups;
  auto put_summary = [&](const std::vector<uint8_t>& r) {
    put(r);
    summary_crc = crc32(summary_crc, r.data(), r.size());
  };
  auto group = [&](Op op, const std::vector<std::vector<uint8_t>>& records) {
    if (records.empty()) return;
    const uint64_t start = offset_;
    for (const auto& r : records) put_summary(r);
    groups.push_back({op, {start, offset_ - start}});
  };
  std::vector<std::vector<uint8_t>> rs;
  for (const Schema& s : schemas_) {
    Bytes b;
    b.le(s.id);
    b.str(s.name);
    b.str(s.encoding);
    b.str(s.data);
    rs.push_back(record(kSchema, b));
  }
  group(kSchema, rs);
  rs.clear();
  for (const Channel& ch : channels_) {
    Bytes b;
    b.le(ch.id);
    b.le(ch.schema_id);
    b.str(ch.topic);
    b.str(ch.message_encoding);
    b.le(static_cast<uint32_t>(0));
    rs.push_back(record(kChannel, b));
  }
  group(kChannel, rs);
  rs.clear();
  {
    Bytes b;
    b.le(message_count_);
    b.le(static_cast<uint16_t>(schemas_.size()));
    b.le(static_cast<uint32_t>(channels_.size()));
    b.le(static_cast<uint32_t>(0));  // attachments
    b.le(static_cast<uint32_t>(0));  // metadata
    b.le(static_cast<uint32_t>(chunk_indexes_.size()));
    b.le(start_time_);
    b.le(end_time_);
    b.le(static_cast<uint32_t>(channel_counts_.size() * 10));  // map<u16, u64>: byte length
    for (const auto& [id, n] : channel_counts_) {
      b.le(id);
      b.le(n);
    }
    rs.push_back(record(kStatistics, b));
  }
  group(kStatistics, rs);
  rs.clear();
  for (const ChunkIndex& ci : chunk_indexes_) {
    Bytes b;
    b.le(ci.start_time);
    b.le(ci.end_time);
    b.le(ci.chunk_offset);
    b.le(ci.chunk_length);
    b.le(static_cast<uint32_t>(ci.index_offsets.size() * 10));  // map<u16, u64>
    for (const auto& [ch, off] : ci.index_offsets) {
      b.le(ch);
      b.le(off);
    }
    b.le(ci.index_length);
    b.str("");      // compression
    b.le(ci.size);  // compressed size
    b.le(ci.size);  // uncompressed size
    rs.push_back(record(kChunkIndex, b));
  }
  group(kChunkIndex, rs);
  const uint64_t summary_offset_start = offset_;
  for (const auto& [op, range] : groups) {
    Bytes b;
    b.le(static_cast<uint8_t>(op));
    b.le(range.first);
    b.le(range.second);
    put_summary(record(kSummaryOffset, b));
  }
  // Footer: the CRC runs over the summary and the footer up to its own field.
  Bytes f;
  f.le(summary_start);
  f.le(summary_offset_start);
  std::vector<uint8_t> head = {static_cast<uint8_t>(kFooter)};
  for (int i = 0; i < 8; ++i) head.push_back(static_cast<uint8_t>(uint64_t{20} >> (8 * i)));
  summary_crc = crc32(summary_crc, head.data(), head.size());
  summary_crc = crc32(summary_crc, f.b.data(), f.b.size());
  f.le(summary_crc);
  put(record(kFooter, f));
  put(std::vector<uint8_t>(kMagic, kMagic + 8));
  const bool ok = !failed_ && std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw ConfigError(path_, "--mcap", "write failed");
}

}  // namespace poise::mcap
