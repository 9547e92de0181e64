#pragma once
// The on-disk format of `poised --record FILE`: a fixed header, then one CycleRecord per
// cycle, native byte order (x86-64 and the robot's arm64 both little-endian), no gaps. A reader
// checks magic, version and record size before trusting a byte of it.

#include <cstdint>
#include <string>
#include <vector>

#include "rt/pipeline/cycle_record.hpp"

namespace poise::rt {

struct RecordingHeader {
  char magic[8] = {'P', 'O', 'I', 'S', 'E', 'R', 'E', 'C'};
  uint32_t version = 1;
  uint32_t record_size = sizeof(CycleRecord);
  double rate_hz = 0;
  uint64_t seed = 0;
  uint32_t n_joints = 0;
  uint32_t n_channels = 0;
  char driver[16] = {};  // the driver the recording was made with: "sim", "hw", "replay"
  char config[192] = {}; // the configuration file, for the reader's information
};

// Not RT-safe. Reads a whole recording; ConfigError(path, field, reason) when it is not one.
// A file cut short mid-record (power loss, kill -9, a full disk) is read up to its last whole
// record, and warning says where it was cut; every tool that reads recordings (replay, export,
// training) goes through this one reader and prints the warning.
struct Recording {
  RecordingHeader header;
  std::vector<CycleRecord> cycles;
  uint64_t partial_bytes = 0;  // bytes of a cut record after the last whole one (dropped)
  std::string warning;         // "" for a whole file
};
Recording read_recording(const std::string& path);

}  // namespace poise::rt
