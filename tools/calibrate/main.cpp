// poise-calibrate: measures a robot's calibration (current-channel offsets, noise, torque
// constants and idle currents, the IMU's mounting, the servos' signs) and writes the file the
// robot YAML's `calibration:` key names (docs/robot-setup.md). Refuses (exit 2, naming the
// channel) a fit it cannot trust, and then writes no calibration file.

#include <time.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "estimators/model/robot_model.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "rt/poised/poised_config.hpp"
#include "tools/calibrate/calibration_procedure.hpp"
#ifdef POISE_HAVE_SIM
#include "drivers/sim/sim_robot.hpp"
#endif
#ifdef POISE_HAVE_HW
#include "drivers/hw/hw_robot.hpp"
#include "drivers/hw/hw_robot_config.hpp"
#endif

namespace {

using namespace poise;

constexpr const char* kUsage = R"(usage: poise-calibrate --config FILE --driver sim|hw --out FILE [options]

Measures the robot's calibration and writes it to --out, the file the robot YAML's
`calibration:` key names (docs/robot-setup.md). Four steps, each asking for a situation:
  1. zero offsets: robot in its stand, servo supply off (board on)
  2. torque constants and idle currents: servos on, the legs hold 11 poses in the stand
  3. IMU mounting: upright, on its back, front, left and right side
  4. servo signs: the stand tilted, each joint moved by +-0.15 rad
On the real robot (--driver hw) each step says what to do and waits for Enter; in the
simulator (--driver sim) the rig does it (lifts the robot into a stand, tilts it, switches the
servos' supply).

  --config FILE        poised's configuration (config/tigerbot.yaml): robot, sim, hw
  --driver sim|hw
  --sim-config FILE    the simulated robot instead of the configuration's (e.g. one whose
                       as_built section perturbs K, offsets and the IMU mounting)
  --out FILE           the calibration file (written only when every fit is trusted)
  --report FILE        everything measured, as JSON (written in any case)
  --yes                hw: do not wait for Enter between steps (scripted runs)
  --settle-s S         still time before each measurement (default 0.7)
  --measure-s S        averaging time of each measurement (default 0.5)
  --max-k-rel-se X     refuse a channel whose K is more uncertain than this (default 0.02)
  --no-joint-angles    ignore the angles the driver reports, as with the SSC-32, which reports
                       none: the servos' sag under gravity is then fitted (step 2)

Exit codes: 0 written; 2 bad input or a fit refused (the message names the channel or joint);
1 a runtime failure (no samples from a board).
)";

#ifdef POISE_HAVE_SIM
class SimRig final : public calib::Rig {
 public:
  explicit SimRig(const sim::SimConfig& cfg) : robot_(cfg) {}
  void prepare(const calib::Situation& s) override {
    std::fprintf(stderr, "poise-calibrate:   (sim) %s\n", s.instruction.c_str());
    // The stand holds the pelvis 0.75 m up: the legs hang clear of the floor at any tilt.
    if (!have_stand_ || s.stand_rpy_rad != rpy_) robot_.hold_in_stand(true, s.stand_rpy_rad, 0.75);
    have_stand_ = true;
    rpy_ = s.stand_rpy_rad;
    robot_.set_servo_power(s.servo_power);
  }
  void cycle(const JointCommand& cmd, SensorFrame& out) override {
    t_ns_ += 1'000'000;
    robot_.write(t_ns_, cmd);
    robot_.read(t_ns_, out);
    if (robot_.fault().active) {
      throw std::runtime_error(std::string("the simulator failed: ") + robot_.fault().where.data());
    }
  }
  double period_s() const override { return 1e-3; }

 private:
  sim::SimRobot robot_;
  int64_t t_ns_ = 0;
  bool have_stand_ = false;
  std::array<double, 3> rpy_{};
};
#endif

#ifdef POISE_HAVE_HW
class HwRig final : public calib::Rig {
 public:
  HwRig(hw::HwRobotConfig cfg, bool wait_for_enter)
      : robot_(std::move(cfg)), wait_(wait_for_enter) {
    robot_.activate();
    clock_gettime(CLOCK_MONOTONIC, &next_);
  }
  ~HwRig() override { robot_.deactivate(); }
  void prepare(const calib::Situation& s) override {
    std::fprintf(stderr, "poise-calibrate: >> %s%s\n", s.instruction.c_str(),
                 wait_ ? " Then press Enter." : "");
    if (wait_) {
      std::string line;
      std::getline(std::cin, line);
    }
    clock_gettime(CLOCK_MONOTONIC, &next_);
  }
  void cycle(const JointCommand& cmd, SensorFrame& out) override {
    next_.tv_nsec += 10'000'000;  // 100 Hz: the board's frame rate
    if (next_.tv_nsec >= 1'000'000'000) {
      next_.tv_nsec -= 1'000'000'000;
      ++next_.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const int64_t t_ns = static_cast<int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
    robot_.write(t_ns, cmd);
    robot_.read(t_ns, out);
  }
  double period_s() const override { return 0.01; }

 private:
  hw::HwRobot robot_;
  bool wait_ = true;
  timespec next_{};
};
#endif

void print_table(const calib::CalibrationResult& r) {
  std::printf("%-3s %-4s %10s %7s %10s %9s %8s %8s  %s\n", "ch", "jnt", "offset", "noise", "K_Nm/A",
              "idle_mA", "K_se_%", "R2", "note");
  for (const calib::ChannelResult& c : r.channels) {
    if (c.fitted) {
      std::printf("%-3d %-4s %10.3f %7.3f %10.4f %9.2f %8.3f %8.5f  %s\n", c.channel, c.short_name.c_str(),
                  c.offset_counts, c.noise_counts, c.K_Nm_per_A, 1000 * c.idle_A, 100 * c.k_rel_se,
                  c.line.r_squared, c.refused.c_str());
    } else {
      std::printf("%-3d %-4s %10.3f %7.3f %10s %9s %8s %8s  %s%s\n", c.channel, c.short_name.c_str(),
                  c.offset_counts, c.noise_counts, "-", "-", "-", "-", c.not_fitted_why.c_str(),
                  c.refused.empty() ? "" : ("; " + c.refused).c_str());
    }
  }
  if (r.measured_angles) {
    std::printf("joint angles: as the driver measured them\n");
  } else {
    std::printf("joint angles: commanded, less the servos' fitted sag of %.4f rad/N·m\n",
                r.servo_compliance_rad_per_Nm);
  }
  if (r.imu.ok) {
    const Eigen::Vector3d rpy = model::rpy_from_rotation(r.imu.R_IS);
    std::printf("imu mount rpy %.4f %.4f %.4f rad, gravity residual %.4f m/s2, bias %.3f %.3f %.3f m/s2 %s\n",
                rpy.x(), rpy.y(), rpy.z(), r.imu.rms_residual_mps2, r.imu.bias_mps2.x(),
                r.imu.bias_mps2.y(), r.imu.bias_mps2.z(), r.imu_refused.c_str());
  } else {
    std::printf("imu: %s\n", r.imu_refused.c_str());
  }
  for (const calib::SignResult& s : r.signs) {
    std::printf("sign %-14s %s agreement %6.2f (%.0f mA predicted) %s\n", s.joint.c_str(),
                s.checked ? "checked" : "-------", s.agreement, 1000 * s.predicted_A, s.why.c_str());
  }
}

int run(int argc, char** argv) {
  const CliArgs args(argc, argv,
                     {.valued = {"--config", "--driver", "--sim-config", "--out", "--report",
                                 "--settle-s", "--measure-s", "--max-k-rel-se"},
                      .switches = {"--yes", "--no-joint-angles"}});
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  const PoisedConfig cfg = load_poised_config(args.required("--config"));
  const std::string driver = args.required("--driver");
  if (driver != "sim" && driver != "hw") {
    throw ConfigError("command line", "--driver", "must be sim or hw, got '" + driver + "'");
  }
  const std::string out = args.required("--out");
  calib::ProcedureOptions opt;
  opt.settle_s = args.real("--settle-s", opt.settle_s, 0.0, 60.0);
  opt.measure_s = args.real("--measure-s", opt.measure_s, 0.01, 60.0);
  opt.max_k_rel_se = args.real("--max-k-rel-se", opt.max_k_rel_se, 1e-6, 1.0);
  opt.use_joint_feedback = !args.has("--no-joint-angles");
  const model::RobotModel model = model::load_robot_model(cfg.robot);

  std::unique_ptr<calib::Rig> rig;
  if (driver == "sim") {
#ifdef POISE_HAVE_SIM
    sim::SimConfig sc = sim::load_sim_config(args.str("--sim-config", cfg.sim));
    sc.mode = sim::SimMode::kLockstep;
    rig = std::make_unique<SimRig>(sc);
#else
    throw ConfigError("command line", "--driver", "sim: this build has no simulator");
#endif
  } else {
#ifdef POISE_HAVE_HW
    if (cfg.hw.empty()) throw ConfigError(cfg.file, "hw", "is needed for --driver hw");
    rig = std::make_unique<HwRig>(hw::load_hw_robot_config(cfg.hw, model), !args.has("--yes"));
#else
    throw ConfigError("command line", "--driver", "hw: this build has no hardware drivers");
#endif
  }
  const calib::CalibrationResult r = calib::run_calibration(model, *rig, opt);
  print_table(r);
  if (args.has("--report")) {
    std::ofstream(args.required("--report")) << calib::calibration_json(model, r);
  }
  if (!r.trusted()) {
    std::fprintf(stderr, "poise-calibrate: refused, %s; %s not written\n", r.first_refusal().c_str(),
                 out.c_str());
    return kExitBadInput;
  }
  {
    std::ofstream f(out);
    if (!f) throw ConfigError("command line", "--out", "cannot write " + out);
    f << calib::calibration_yaml(model, r);
  }
  // What was written must read back through the one reader.
  model::RobotModel check = model;
  model::apply_calibration_file(check, out);
  std::fprintf(stderr,
               "poise-calibrate: wrote %s; name it in %s as `calibration: <path relative to it>`\n",
               out.c_str(), cfg.robot.c_str());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return poise::run_program("poise-calibrate", run, argc, argv); }
