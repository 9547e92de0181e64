#pragma once
// A servo's supply current from its motor's effort (docs/method.md §2): I = I_idle + |tau|/K, plus
// the no-load current the motor draws whenever it turns (gear and brush friction). The sign of the
// torque is lost, as on the robot: the sensor sits on the supply line.

#include <algorithm>
#include <cmath>

namespace poise::sim {

struct SupplyCurrentParams {
  double idle_A = 0.005;                   // RS-1270 idle
  double torque_constant_Nm_per_A = 0.69;  // K = 3.43 N·m / (5 A - 5 mA)
  double noload_A = 0.145;                 // "operating 150 mA" less idle: turning, unloaded
  double noload_full_speed_radps = 0.5;    // the friction current ramps up below this speed
};

// RT-safe. Unit: [A].
inline double supply_current_A(const SupplyCurrentParams& p, double torque_Nm,
                               double motor_speed_radps) {
  const double turning = std::min(1.0, std::abs(motor_speed_radps) / p.noload_full_speed_radps);
  return p.idle_A + std::abs(torque_Nm) / p.torque_constant_Nm_per_A + p.noload_A * turning;
}

}  // namespace poise::sim
