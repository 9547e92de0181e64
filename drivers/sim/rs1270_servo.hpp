#pragma once
// The Roboard RS-1270 hobby servo as the simulator drives it (docs/method.md §1): a position servo
// whose input is the commanded pulse width. Inside: a proportional controller on the output-shaft
// potentiometer with a deadband, a DC motor whose torque falls linearly with speed (stall
// torque 3.43 N·m at 0 rad/s, none at the no-load speed 9.5 rad/s, which is the speed limit),
// and gear backlash (the thesis's "leeway") between the motor and the output shaft.
//
// The potentiometer is on the output shaft, so when a push turns the output through the play
// the position loop sees the error at once and drives the motor. With the teeth apart the
// motor's torque, stall·(duty − ω_m/ω0), accelerates only its own rotor (inertia reflected
// through the gears), and it draws the current of that torque while it does: the supply current
// follows the motor's torque (motor_torque_Nm), not only the torque delivered to the output.
//
// Shaft coordinates: theta is the servo's own output angle, 0 at the neutral pulse. The caller
// maps joint angles to shaft angles (mounting sign and offset).

namespace poise::sim {

// Unit: as in each name. Defaults are the RS-1270's datasheet values where it has them.
struct Rs1270Params {
  double neutral_us = 1500.0;         // pulse width of shaft angle 0
  double us_per_rad = 636.62;         // 2000 us over 180 degrees
  double stall_torque_Nm = 3.43;      // at 7.4 V; also the drive's current limit
  double noload_speed_radps = 9.5;    // 60 degrees in 0.11 s
  double full_duty_error_rad = 0.1;   // position error at which the drive reaches full duty
  double derivative_s = 0.0;          // D term: drive from -derivative_s * shaft speed, as error
  double deadband_us = 2.0;           // no drive while |error - D term| is inside this band
  double backlash_rad = 0.0105;       // total gear play (0.6 degrees)
  double gear_friction_Nm = 0.02;     // Coulomb friction of the gear train on the output
  double friction_speed_radps = 0.1;  // friction is smoothed (tanh) below this speed
  double rotor_inertia_kgm2 = 0.001;  // rotor reflected through the gears (0: a massless rotor)
};

// Per-servo mutable state. Plain data, sized once.
struct Rs1270State {
  double gap_rad = 0.0;  // motor side minus output side, within +-backlash/2
  double duty = 0.0;     // drive duty in [-1, 1] (sign = direction)
  double motor_speed_radps = 0.0;
  double torque_Nm = 0.0;        // torque the motor delivers to the output shaft this step
  double motor_torque_Nm = 0.0;  // the motor's own torque (draws current): = torque_Nm engaged,
                                 // what accelerates the rotor while crossing the play
  double friction_Nm = 0.0;      // gear friction on the output shaft this step
  bool engaged = true;           // gear teeth in contact
};

// Pulse width to the servo's target shaft angle. Unit: [rad].
inline double rs1270_target_rad(const Rs1270Params& p, double pulse_us) {
  return (pulse_us - p.neutral_us) / p.us_per_rad;
}

// RT-safe. Advances one servo by dt_s given the output shaft's angle and speed (from the
// physics) and returns the torque on the output shaft: the motor's (s.torque_Nm) plus the gear
// friction (s.friction_Nm). The current is drawn by s.motor_torque_Nm. Unit: [N·m].
double rs1270_step(const Rs1270Params& p, Rs1270State& s, double pulse_us, double theta_rad,
                   double theta_dot_radps, double dt_s);

}  // namespace poise::sim
