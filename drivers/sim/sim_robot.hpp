#pragma once
// The simulated TigerBot: the robot behind poise::RobotIo, as its hardware behaves (docs/method.md
// §1-§3, §7). MuJoCo runs the URDF's rigid bodies on a floor; each joint is driven by an RS-1270
// servo model from the pulse width the SSC-32 would send; each sensed servo's supply current goes
// through the INA196/RC/ADC chain to the 10-bit counts the Arduino reports; the neck IMU reads
// through its chips' models. Pushes are scheduled forces at named points (R1-R10).
//
//   poise::sim::SimConfig cfg = poise::sim::load_sim_config("config/sim/tigerbot_sim.yaml");
//   poise::sim::SimRobot robot(cfg);                  // allocates, settles the standing robot
//   robot.schedule_push(poise::sim::parse_push_spec("R1:medium@1.0"));
//   for (int64_t t = 0; ...; t += 1'000'000) {         // loop time, ns; time 0 = first read
//     robot.read(t, frame);                            // physics runs up to t (lockstep)
//     if (robot.fault().active) ...                    // blow-up: when and where
//     robot.write(t, command);
//   }
//   robot.ground_truth().max_tilt_deg; robot.push_log();
//
// Copy and move: neither (owns MuJoCo's model and data).

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/io/robot_io.hpp"
#include "drivers/io/servo_faults.hpp"
#include "drivers/io/servo_pulse.hpp"
#include "drivers/sim/imu_model.hpp"
#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/rs1270_servo.hpp"
#include "drivers/sim/sensing_chain.hpp"
#include "drivers/sim/sim_config.hpp"
#include "drivers/sim/sim_rng.hpp"
#include "drivers/sim/supply_current.hpp"

struct mjModel_;
struct mjData_;

namespace poise::sim {

// Owners of MuJoCo's model and data (mj_deleteModel, mj_deleteData), so that nothing leaks
// when SimRobot's constructor throws half-way.
struct MjModelDeleter {
  void operator()(mjModel_* m) const;
};
struct MjDataDeleter {
  void operator()(mjData_* d) const;
};
using MjModelPtr = std::unique_ptr<mjModel_, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData_, MjDataDeleter>;

// Where sensor `name`'s values start in mjData::sensordata. Throws ConfigError(file, "(model)",
// ...) when the model has no such sensor. Not RT-safe.
int sensor_adr(const mjModel_* m, const char* name, const std::string& file);

// Pulses the simulated servos were commanded (the SSC-32 driver counts the same).
struct SimPulseStats {
  uint64_t clamped = 0;  // an angle beyond the servo's pulse range (the limiter never sends one)
  uint64_t held = 0;     // a NaN angle: the last pulse held
};

// A numerical blow-up, as a value: once active, the physics stops and every frame is flagged
// kSampleCorrupt.
struct SimFault {
  bool active = false;
  double t_s = 0.0;               // simulated time since the run's start
  std::array<char, 160> where{};  // e.g. "qvel of r_knee = 3.1e+02" (the worst dof)
};

// What really happened, for reports and tests (never seen by the controller).
struct SimGroundTruth {
  double t_s = 0.0;            // simulated time since the run's start
  double tilt_deg = 0.0;       // angle between the root link's z axis and the vertical
  double max_tilt_deg = 0.0;   // since the run's start
  bool fallen = false;         // tilt or pelvis height beyond the config's limits, ever
  double fallen_t_s = -1.0;    // first time fallen, -1 if never
  double root_height_m = 0.0;  // root link origin above the floor
};

// One scheduled push and, once it has started, what was applied.
struct PushRecord {
  std::string spec;       // as written
  std::string region;     // "R1"
  std::string direction;  // "front", "left", "back", "right" or "<deg>deg"
  std::string body;       // where it landed
  double t_s = 0.0;       // start. Unit: [s]
  double from_deg = 0.0;  // where it came from, robot frame (0 front, 90 left)
  double duration_s = 0.0;
  PushShape shape = PushShape::kHalfSine;
  bool applied = false;              // the push has started
  double magnitude_Nm = 0.0;         // peak torque about the feet (force x height above the floor)
  double force_N = 0.0;              // peak force
  double height_m = 0.0;             // the point's height above the floor at the push's start
  std::array<double, 3> offset_B{};  // the point's offset from the region's point (link frame)
};

class SimRobot final : public RobotIo, public LimpServos {
 public:
  // Not RT-safe. Builds the model, allocates everything, puts the robot on the floor in its
  // standing pose and lets it settle for cfg.settle_s. Throws ConfigError.
  explicit SimRobot(const SimConfig& cfg);
  ~SimRobot() override;
  SimRobot(const SimRobot&) = delete;
  const SimPulseStats& pulse_stats() const { return pulse_stats_; }
  SimRobot& operator=(const SimRobot&) = delete;

  // RT-safe, allocation-free. Advances the physics to t_ns (lockstep) and samples every sensor.
  void read(int64_t t_ns, SensorFrame& out) override;
  // RT-safe, allocation-free. Angles to SSC-32 pulse widths through the one mapping
  // (servo_pulse_us: the robot YAML's calibration, rounded to 1 us, a NaN holds the last
  // pulse); the servos follow from the next step.
  void write(int64_t t_ns, const JointCommand& cmd) override;
  // RT-safe. A limp servo's drive produces no torque from the next physics step on (the joint
  // moves freely but for the body's own dynamics) and it draws only its idle current; reset()
  // makes every servo work again.
  void set_servo_limp(int joint, bool limp) override;

  // Not RT-safe (calibration procedures, tests). The servos' supply switched off (every servo
  // limp and drawing nothing: what the current channels read then is their zero offset) or on
  // again.
  void set_servo_power(bool on);
  // Not RT-safe. The robot lifted into a stand: the pelvis moved to height_m above the floor
  // with the orientation R_WP = Rz(yaw) Ry(pitch) Rx(roll) (URDF rpy, rad), held there by a
  // stiff spring (the stand's compliance: 2 mm under the robot's weight) while the legs hang
  // and move freely; the servos keep their commands. hold = false releases it (the robot then
  // drops to the floor).
  void hold_in_stand(bool hold, const std::array<double, 3>& rpy_rad, double height_m);

  // Not RT-safe. Back to the settled standing robot of construction, with a new seed: no
  // pushes, time origin at the next read. Identical to a freshly built SimRobot whose config
  // has this seed (test reset_is_the_same_robot_as_a_fresh_one), without rebuilding the model
  // or settling again: for campaigns and optimisers that run many trials.
  void reset(uint64_t seed);

  // Not RT-safe (allocates the log entry). Throws ConfigError for a region the sim YAML does
  // not define. Pushes may be scheduled at any time; one in the past starts at once.
  void schedule_push(const PushSpec& spec);

  const SimFault& fault() const { return fault_; }
  const SimGroundTruth& ground_truth() const { return truth_; }
  const std::vector<PushRecord>& push_log() const { return log_; }
  double realtime_slip_s() const { return static_cast<double>(slip_ns_) * 1e-9; }

  // The description's joint order (robot YAML), the current channels' joints, and the pose the
  // robot stands in after construction.
  const SimConfig& config() const { return cfg_; }
  int n_joints() const { return static_cast<int>(joints_.size()); }
  int n_channels() const { return static_cast<int>(channels_.size()); }
  const std::vector<double>& standing_q_rad() const { return cfg_.robot.standing_q_rad; }
  const std::string& mjcf() const { return mjcf_; }

  // Inspection for tests and tools (not RT-relevant): servo torque and supply current of a
  // joint (description order) at the last physics step, and its pulse command.
  double joint_torque_Nm(int j) const { return joints_[j].tau_joint_Nm; }
  double joint_supply_A(int j) const { return joints_[j].i_supply_A; }
  double joint_pulse_us(int j) const { return joints_[j].pulse_us; }
  // The voltage on a current channel's RC filter, i.e. at the board's ADC input (no ADC
  // noise): what poise-emu --firmware feeds the simulated board's converter. Unit: [V]
  double adc_input_V(int channel) const {
    return channels_[channel].chain.v_filter_V + channels_[channel].offset_V;
  }
  const mjModel_* model() const { return m_.get(); }
  const mjData_* data() const { return d_.get(); }

 private:
  struct Joint {
    int qpos_adr = 0, dof_adr = 0;
    double sign = 1.0, offset_rad = 0.0;
    ServoPulseMap map;
    double pulse_us = 1500.0;
    Rs1270State servo{};
    double tau_joint_Nm = 0.0;
    double i_supply_A = 0.0;
    double i_accum_A = 0.0;  // summed over a step's substeps
    bool limp = false;       // fault injection: the drive produces nothing
    SupplyCurrentParams current{};  // this servo's K and idle draw (the sim config's as-built)
  };
  struct Channel {
    int joint = 0;
    SensingChainState chain{};
    double offset_V = 0.0;  // the amplifier's output offset (as built)
  };
  struct Stand {
    bool active = false;
    std::array<double, 3> p_W{};     // the pelvis origin it holds
    std::array<double, 4> q_WP{};    // and its orientation (w, x, y, z)
  };
  void apply_stand();                              // the stand's spring, if holding
  std::array<double, 3> imu_sensor_axes(int adr) const;  // a sensor's value in the board's axes
  struct Push {
    int record = 0;  // index into log_
    int body = 0, site = 0;
    int64_t start_ns = 0, dur_ns = 0;
    bool torque_spec = true;
    double peak = 0.0;  // N·m or N, per torque_spec
    double from_deg = 0.0;
    PushShape shape = PushShape::kHalfSine;
    bool started = false, done = false;
    std::array<double, 3> dir_W{};
    std::array<double, 3> offset_B{};  // from the region's site, in the body's frame
    double force_N = 0.0;
  };

  void place_standing();
  void apply_seed(uint64_t seed);  // noise stream, PWM phases, IMU per-run errors
  void step_physics();             // one timestep: substeps of servos + MuJoCo, then sensors
  void apply_pushes();
  void check_fault();
  void update_truth();
  void set_fault(const char* what, int dof, double value);

  SimConfig cfg_;
  std::string mjcf_;
  MjModelPtr m_;
  MjDataPtr d_;
  std::vector<Joint> joints_;
  std::vector<Channel> channels_;
  std::vector<Push> pushes_;
  std::vector<PushRecord> log_;
  ImuModel imu_;
  std::array<double, 9> R_SI_{1, 0, 0, 0, 1, 0, 0, 0, 1};  // imu link -> sensor axes (as built)
  bool servo_power_ = true;
  Stand stand_;
  SimRng rng_;
  int gyro_adr_ = 0, accel_adr_ = 0;
  int root_body_ = 0;
  int64_t step_ns_ = 1'000'000;
  int64_t sim_ns_ = 0;  // simulated time since the run's start
  int64_t t0_ns_ = 0;   // loop time of the run's start (first read)
  bool have_t0_ = false;
  int64_t slip_ns_ = 0;
  uint32_t seq_ = 0;
  double standing_height_m_ = 0.0;
  std::array<int, 3> warn_seen_{};
  SimFault fault_;
  SimGroundTruth truth_;
  SimPulseStats pulse_stats_;
  // The settled robot, for reset().
  MjDataPtr snapshot_d_;
  std::vector<Joint> snapshot_joints_;
  std::vector<Channel> snapshot_channels_;
  SimGroundTruth snapshot_truth_;
  std::array<int, 3> snapshot_warn_{};
};

}  // namespace poise::sim
