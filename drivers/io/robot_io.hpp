#pragma once
// The robot behind one small interface, in the shape of ros2_control's SystemInterface:
// configure/activate outside the loop, read/write inside it. The simulated robot, the real
// hardware and a recording all implement it, so the pipeline code is the same for all three.

#include <cstdint>
#include <vector>

#include "drivers/io/link_counter.hpp"

#include "drivers/io/sensor_frame.hpp"

namespace poise {

class RobotIo {
 public:
  virtual ~RobotIo() = default;

  // Not RT-safe: open devices, start IO threads, allocate. Called once before the loop.
  virtual void activate() {}
  // Not RT-safe: stop IO threads, close devices. Called once after the loop.
  virtual void deactivate() {}

  // RT-safe: the latest inputs at loop time t_ns. Never blocks; a missing or stale input is
  // reported through the sample's flags, never by waiting. A simulator in lockstep advances
  // its physics to t_ns here.
  virtual void read(int64_t t_ns, SensorFrame& out) = 0;

  // RT-safe: hand this cycle's joint targets to the servos. Never blocks.
  virtual void write(int64_t t_ns, const JointCommand& cmd) = 0;

  // Not RT-safe (any non-RT thread, while the loop runs): appends every counter of the
  // driver's links to its devices. Drivers without a wire (simulator, replay) have none.
  virtual void link_counters(std::vector<LinkCounter>& /*out*/) const {}
};

}  // namespace poise
