#pragma once
// What a simulated robot offers fault injection beyond RobotIo: a servo made limp (its drive
// produces no torque, the joint moves freely but for gear friction, and its supply current falls
// to the servo's idle draw). The real robot has no such switch; faults/FaultyRobot uses it.

namespace poise {

class LimpServos {
 public:
  virtual ~LimpServos() = default;
  // RT-safe. joint: description order; out of range is ignored.
  virtual void set_servo_limp(int joint, bool limp) = 0;
};

}  // namespace poise
