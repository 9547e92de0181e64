#pragma once
// A recording played back as a robot: read() hands the pipeline the inputs recorded for the
// cycle at that loop time, write() takes the command. The recorded outputs stay available, so
// the caller can check that the pipeline reproduces them byte for byte. After the last
// recorded cycle read() reports kDriverFaultEndOfInput.

#include <cstdint>
#include <string>

#include "drivers/io/robot_io.hpp"
#include "rt/pipeline/recording_format.hpp"

namespace poise {

class ReplayRobot final : public RobotIo {
 public:
  // Not RT-safe: loads the whole recording (ConfigError if it is not one).
  explicit ReplayRobot(const std::string& path);

  void read(int64_t t_ns, SensorFrame& out) override;
  void write(int64_t t_ns, const JointCommand& cmd) override;

  const rt::RecordingHeader& header() const { return rec_.header; }
  std::size_t cycles() const { return rec_.cycles.size(); }
  // "" for a whole recording; else where it was cut short (read_recording).
  const std::string& warning() const { return rec_.warning; }
  // The recorded cycle that the last read() replayed.
  const rt::CycleRecord& current() const { return rec_.cycles[index_ ? index_ - 1 : 0]; }
  // Loop time of the cycle the next read() replays; -1 after the last.
  int64_t next_t_ns() const {
    return index_ < rec_.cycles.size() ? rec_.cycles[index_].t_ns : -1;
  }
  // Loop time of the first recorded cycle, minus one period: where the loop clock must start
  // so that cycle k's deadline equals the recorded one.
  int64_t clock_start_ns() const;
  // read() calls whose loop time differed from the recording's (a different --rate).
  uint64_t time_mismatches() const { return time_mismatches_; }

 private:
  rt::Recording rec_;
  std::size_t index_ = 0;
  uint64_t time_mismatches_ = 0;
};

}  // namespace poise
