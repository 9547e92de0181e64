#pragma once
// A fault injected at the driver boundary, as the command line writes it:
//
//   WHAT:KIND@T[+DUR][,sigma_A=X | ,sigma=X]
//
//   WHAT   current_board | imu | servos | servo:<joint> (the robot description's short name)
//          | loop
//   KIND   stale    no new samples: the last one stays, with its old time stamp
//          nan      non-finite values (IMU, joint feedback); the current board's integer counts
//                   have no NaN, so they read 0xFFFF, beyond any ADC's range
//          stuck    the last values again, with fresh time stamps (a frozen ADC or IMU)
//          noise    a burst of Gaussian noise: current_board sigma_A=X in amps, turned into
//                   each channel's counts through its board's counts per ampere, so the same
//                   spec is the same current on any board; imu sigma=X in rad/s (gyro) and
//                   m/s^2 (accel). The current board's sigma= (once its ADC counts, a
//                   different current on every board) is refused
//          dead     the device is gone: no samples (servos: no commands reach them, no
//                   feedback); back after DUR. Gone longer than device_lost_after_ms is a lost
//                   device (kDriverFaultDeviceLost)
//          limp     the servo produces no torque (acts in the simulator's actuator)
//          overrun  the RT thread stalls for DUR (WHAT is loop)
//   T      seconds from the run's start (a campaign: from its scenario's reference time)
//   DUR    seconds; without it the fault lasts to the end of the run (overrun needs it)
//
// Which kinds each WHAT takes: current_board and imu: stale nan stuck noise dead; servos (their
// joint feedback, and the bus): stale nan dead limp; servo:<joint>: nan limp; loop: overrun.
// (A standing robot's joint feedback repeats exactly on a real encoder, so stuck or noisy
// feedback is not a fault a reader could tell; TigerBot's SSC-32 servos report none at all.)
// Examples: imu:nan@2.0+0.2   current_board:stuck@2+0.5   servo:r_knee:limp@2
//           current_board:noise@2+0.1,sigma_A=0.1   imu:noise@2+0.1,sigma=0.5
//           loop:overrun@2+0.03

#include <string>
#include <vector>

namespace poise::faults {

enum class FaultTarget { kCurrentBoard, kImu, kServos, kServo, kLoop };
enum class FaultKind { kStale, kNan, kStuck, kNoise, kDead, kLimp, kOverrun };

struct FaultSpec {
  std::string text;  // as written, for messages and the report
  std::string device;  // WHAT as written: "imu", "servo:r_knee", ...
  FaultTarget target = FaultTarget::kImu;
  int joint = -1;  // kServo: the joint, description order
  FaultKind kind = FaultKind::kStale;
  double t_s = 0.0;    // start. Unit: [s]
  double dur_s = 0.0;  // <= 0: to the end of the run. Unit: [s]
  double sigma_A = 0.0;    // kNoise on current_board: the burst's sigma. Unit: [A]
  double sigma_imu = 0.0;  // kNoise on imu: the burst's sigma. Unit: [rad/s] gyro, [m/s^2] accel
};

// Not RT-safe. Parses one spec; joint_names are the description's short names (for
// servo:<joint>). Throws ConfigError("command line", flag, "'SPEC': reason") on a malformed
// spec, an unknown device, joint or kind, a kind the device cannot have, a negative time, a
// non-positive duration or sigma, or a sigma option the device does not take.
FaultSpec parse_fault_spec(const std::string& text, const std::vector<std::string>& joint_names,
                           const std::string& flag = "--fault");

// Throws ConfigError when the fault starts at or after the end of a run of duration_s.
void check_fault_in_run(const FaultSpec& spec, double duration_s,
                        const std::string& flag = "--fault");

const char* fault_target_name(FaultTarget t);  // "current_board", ... ("servo" for kServo)
const char* fault_kind_name(FaultKind k);      // "stale", ...
// A sensor fault (current_board, imu, servos' feedback): detected from the samples alone.
bool is_sensor_fault(const FaultSpec& spec);

}  // namespace poise::faults
