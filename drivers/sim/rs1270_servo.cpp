#include "drivers/sim/rs1270_servo.hpp"

#include <algorithm>
#include <cmath>

namespace poise::sim {

double rs1270_step(const Rs1270Params& p, Rs1270State& s, double pulse_us, double theta_rad,
                   double theta_dot_radps, double dt_s) {
  const double deadband_rad = p.deadband_us / p.us_per_rad;
  const double err = rs1270_target_rad(p, pulse_us) - theta_rad - p.derivative_s * theta_dot_radps;
  // A dead zone, not a gate: the drive grows from zero at the band's edge, so the torque is a
  // continuous function of the error (a gate would kick by kp*deadband at the edge).
  double err_db = 0.0;
  if (err > deadband_rad) err_db = err - deadband_rad;
  if (err < -deadband_rad) err_db = err + deadband_rad;
  s.duty = std::clamp(err_db / p.full_duty_error_rad, -1.0, 1.0);

  // DC motor at duty d: torque = stall * (d - w/w0). Evaluated at the output's speed (teeth in
  // contact); the back-EMF term is the servo's damping and makes w0 its speed limit.
  const double half_gap = 0.5 * p.backlash_rad;
  const double tau_engaged =
      std::clamp(p.stall_torque_Nm * (s.duty - theta_dot_radps / p.noload_speed_radps),
                 -p.stall_torque_Nm, p.stall_torque_Nm);
  const bool at_pos = s.gap_rad >= half_gap - 1e-12;
  const bool at_neg = s.gap_rad <= -half_gap + 1e-12;
  s.engaged = (at_pos && tau_engaged > 0.0) || (at_neg && tau_engaged < 0.0);
  if (p.backlash_rad <= 0.0) s.engaged = true;

  if (s.engaged) {
    // Teeth in contact: the rotor turns with the output (an impact on engagement takes the
    // rotor to the output's speed; its inertia is in the joint's armature).
    s.motor_speed_radps = theta_dot_radps;
    s.torque_Nm = tau_engaged;
    s.motor_torque_Nm = tau_engaged;
  } else {
    // Teeth apart: the motor delivers nothing until it has crossed the play; its torque
    // accelerates the rotor, ω_m → duty·ω0 with the mechanical time constant J·ω0/stall, solved
    // exactly over the step (stable at any dt). That torque is what draws the current.
    const double w_target = s.duty * p.noload_speed_radps;
    const double w0 = s.motor_speed_radps;
    if (p.rotor_inertia_kgm2 > 0.0 && dt_s > 0.0) {
      const double tm_s = p.rotor_inertia_kgm2 * p.noload_speed_radps / p.stall_torque_Nm;
      s.motor_speed_radps = w_target + (w0 - w_target) * std::exp(-dt_s / tm_s);
      s.motor_torque_Nm = std::clamp(p.rotor_inertia_kgm2 * (s.motor_speed_radps - w0) / dt_s,
                                     -p.stall_torque_Nm, p.stall_torque_Nm);
    } else {
      s.motor_speed_radps = w_target;
      s.motor_torque_Nm = 0.0;
    }
    s.torque_Nm = 0.0;
    s.gap_rad = std::clamp(s.gap_rad + (0.5 * (w0 + s.motor_speed_radps) - theta_dot_radps) * dt_s,
                           -half_gap, half_gap);
  }
  // Explicit and smoothed rather than MuJoCo's frictionloss: one constraint row per joint
  // less in the solver, and with the servos' armature it is stable at 1 ms.
  s.friction_Nm = -p.gear_friction_Nm * std::tanh(theta_dot_radps / p.friction_speed_radps);
  return s.torque_Nm + s.friction_Nm;
}

}  // namespace poise::sim
