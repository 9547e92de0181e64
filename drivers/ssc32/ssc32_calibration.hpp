#pragma once
// An SSC-32 output channel: which joint drives it and that joint's angle ↔ pulse mapping
// (drivers/io/servo_pulse.hpp, the one the simulated servos use too), taken from the robot
// description (RobotModel::servo_map). A hobby servo's position is set by the width of a pulse
// repeated every 20 ms.

#include "drivers/io/servo_pulse.hpp"

namespace poise::hw {

// The SSC-32's own pulse range and channel count.
inline constexpr int kSsc32MinPulseUs = 500;
inline constexpr int kSsc32MaxPulseUs = 2500;
inline constexpr int kSsc32Channels = 32;

struct Ssc32Channel {
  int joint = 0;    // index into JointCommand::q_rad (description order)
  int channel = 0;  // SSC-32 output 0..31
  ServoPulseMap map;
};

}  // namespace poise::hw
