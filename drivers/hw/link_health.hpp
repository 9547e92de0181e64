#pragma once
// The hardware link made visible: every counter of HwRobot's devices as LinkCounter rows (for
// the report and telemetry), and one line of link health that changes only when the link's
// state does (a device up / down, frames being rejected, samples going stale, the SSC-32 not
// answering or answering with other pulses than sent). Both read only the lock-free counters
// the drivers publish, from a non-RT thread; nothing here touches the RT thread.

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/current_board/current_board.hpp"
#include "drivers/hw/hw_robot.hpp"
#include "drivers/io/link_counter.hpp"

namespace poise::hw {

// The current board's frames rejected, summed over every cause (framed and legacy parsers).
uint64_t rejected_frames(const CurrentBoardStats& s);

class LinkHealthMonitor final {
 public:
  // Takes the counters as they are now: the first poll's conditions are since then.
  explicit LinkHealthMonitor(const HwRobot& robot);

  // Non-RT. Takes the counters; true when the link's state differs from the previous call's
  // (always on the first), with the line describing it in `line`. A condition that comes
  // from counting (rejecting, missing, stale, not answering, mismatching) holds while its
  // counter grew since the previous call (or construction), so call it at a fixed period
  // (poised: every 0.5 s, the first half a second after the loop starts).
  bool poll(std::string& line);
  // The state as of the last poll, e.g. "current_board up rejecting; imu fresh; ssc32 up".
  const std::string& state() const { return state_; }

 private:
  const HwRobot& robot_;
  bool first_ = true;
  std::string state_;
  CurrentBoardStats board_{};
  HwSampleStats samples_{};
  Ssc32Stats ssc32_{};
  DxlStats dxl_{};
  I2cImuStats i2c_{};
};

}  // namespace poise::hw
