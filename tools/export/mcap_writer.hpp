#pragma once
// A writer of MCAP files (https://mcap.dev/spec, major version 0), the container Foxglove and
// PlotJuggler open like a ROS 2 bag. Debian 12 packages no MCAP library, so this writes the
// published format itself: the header, schemas and channels, messages in uncompressed chunks
// with a message index per channel, and a summary (schemas, channels, statistics, chunk
// indexes, summary offsets) that lets readers seek; chunk and summary CRC-32s. Not RT.

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace poise::mcap {

class McapWriter final {
 public:
  // Opens path for writing and writes the magic and the header (profile: "ros2" for ROS 2
  // message schemas). Throws ConfigError(path, "--mcap", reason) when it cannot.
  McapWriter(const std::string& path, const std::string& profile, const std::string& library);
  ~McapWriter();  // close(), errors ignored
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // A schema (name "sensor_msgs/msg/Imu", encoding "ros2msg", data the message definition).
  // Returns its id (from 1).
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  // A channel on a topic; message_encoding "cdr" for ROS 2. Returns its id (from 0).
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding);
  // One message; times in nanoseconds. Messages may come in any order of time.
  void write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                     uint64_t publish_time_ns, const std::vector<uint8_t>& data);
  // Writes the last chunk, the data end, the summary and the footer, and closes the file.
  // Throws ConfigError when a write failed. Idempotent.
  void close();

  uint64_t messages_written() const { return message_count_; }

 private:
  struct Schema {
    uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    uint16_t id, schema_id;
    std::string topic, message_encoding;
  };
  struct ChunkIndex {
    uint64_t start_time, end_time, chunk_offset, chunk_length, index_length, size;
    std::vector<std::pair<uint16_t, uint64_t>> index_offsets;  // channel -> message index
  };

  void put(const std::vector<uint8_t>& bytes);  // to the file
  void flush_chunk();

  std::string path_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  uint64_t offset_ = 0;  // bytes written so far
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::map<uint16_t, uint64_t> channel_counts_;
  uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;

  // The chunk being filled: its records, time range, and per channel (time, offset) pairs.
  std::vector<uint8_t> chunk_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_empty_ = true;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
};

// CRC-32 (ISO-HDLC, the one MCAP and zlib use) of data, continuing from crc.
uint32_t crc32(uint32_t crc, const uint8_t* data, std::size_t n);

}  // namespace poise::mcap
