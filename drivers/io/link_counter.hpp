#pragma once
// One counter of a driver's link to its devices (frames, rejected frames by cause, stale
// samples, device lost / back, ...), as the report and telemetry carry them. Collected off
// the RT thread (RobotIo::link_counters) from counters the drivers publish lock-free.

#include <cstdint>
#include <string>

namespace poise {

struct LinkCounter {
  std::string device;  // e.g. "current_board", "current_board.serial", "samples"
  std::string name;    // e.g. "crc_errors"
  uint64_t value = 0;
};

}  // namespace poise
