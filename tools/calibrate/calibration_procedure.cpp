#include "tools/calibrate/calibration_procedure.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "estimators/current/channel_calibration.hpp"
#include "estimators/model/gravity.hpp"
#include "estimators/model/kinematics.hpp"

namespace poise::calib {
namespace {

constexpr double kPi = std::numbers::pi;

// What one still window measured: per channel the counts' mean and spread (fresh samples of a
// good frame only), the accelerometer's mean, the joints' mean measured angle where the driver
// reports one.
struct Window {
  int n_cur = 0;
  std::array<double, kMaxCurrentChannels> sum{}, sum2{};
  std::array<int, kMaxCurrentChannels> zeros{};
  int n_imu = 0;
  Eigen::Vector3d accel_sum = Eigen::Vector3d::Zero();
  int n_q = 0;
  std::vector<double> q_sum;

  double mean(int c) const { return n_cur > 0 ? sum[static_cast<size_t>(c)] / n_cur : 0.0; }
  double sd(int c) const {
    if (n_cur < 2) return 0.0;
    const double m = mean(c);
    return std::sqrt(std::max(0.0, sum2[static_cast<size_t>(c)] / n_cur - m * m));
  }
};

class Procedure {
 public:
  Procedure(const model::RobotModel& m, Rig& rig, const ProcedureOptions& o)
      : m_(m), rig_(rig), o_(o), data_(model::make_robot_data(m)) {
    cmd_.n_joints = static_cast<uint16_t>(m.nq());
    for (int j = 0; j < m.nq(); ++j) cmd_.q_rad[static_cast<size_t>(j)] = 0.0;
    n_ch_ = static_cast<int>(m.current_channels.size());
  }

  CalibrationResult run() {
    CalibrationResult r;
    r.channels.resize(static_cast<size_t>(n_ch_));
    for (int c = 0; c < n_ch_; ++c) {
      ChannelResult& cr = r.channels[static_cast<size_t>(c)];
      const model::Joint& J = m_.joints[static_cast<size_t>(m_.current_channels[static_cast<size_t>(c)].joint)];
      cr.channel = c;
      cr.joint = J.name;
      cr.short_name = J.short_name;
    }
    offsets(r);
    torque_constants(r);
    imu_mount(r);
    servo_signs(r);
    return r;
  }

 private:
  std::vector<double> zero_pose() const { return std::vector<double>(static_cast<size_t>(m_.nq()), 0.0); }

  // Both legs alike; rolls outward (the left leg's +x, the right leg's −x) so the legs part.
  std::vector<double> leg_pose(double hip_pitch, double knee, double ankle_pitch, double hip_roll_out,
                               double ankle_roll_out) const {
    std::vector<double> q = zero_pose();
    for (int s = 0; s < 2; ++s) {
      const model::Leg& L = m_.legs[static_cast<size_t>(s)];
      const double out = s == model::kLeft ? 1.0 : -1.0;
      q[static_cast<size_t>(L.q[model::kHipPitch])] = hip_pitch;
      q[static_cast<size_t>(L.q[model::kKnee])] = knee;
      q[static_cast<size_t>(L.q[model::kAnklePitch])] = ankle_pitch;
      q[static_cast<size_t>(L.q[model::kHipRoll])] = out * hip_roll_out;
      q[static_cast<size_t>(L.q[model::kAnkleRoll])] = out * ankle_roll_out;
    }
    return within_limits(q);
  }

  std::vector<double> within_limits(std::vector<double> q) const {
    for (int j = 0; j < m_.nq(); ++j) {
      const model::Joint& J = m_.joints[static_cast<size_t>(j)];
      q[static_cast<size_t>(j)] = std::clamp(q[static_cast<size_t>(j)], J.lower_rad + 0.02, J.upper_rad - 0.02);
    }
    return q;
  }

  // Moves to q over ramp_s, waits settle_s, then measures for measure_s.
  Window hold(const std::vector<double>& q, double measure_s) {
    std::vector<double> from(static_cast<size_t>(m_.nq()));
    for (int j = 0; j < m_.nq(); ++j) from[static_cast<size_t>(j)] = cmd_.q_rad[static_cast<size_t>(j)];
    const double dt = rig_.period_s();
    const int n_ramp = std::max(1, static_cast<int>(std::lround(o_.ramp_s / dt)));
    const int n_settle = static_cast<int>(std::lround(o_.settle_s / dt));
    const int n_meas = std::max(1, static_cast<int>(std::lround(measure_s / dt)));
    for (int i = 1; i <= n_ramp; ++i) {
      const double u = static_cast<double>(i) / n_ramp;
      for (int j = 0; j < m_.nq(); ++j)
        cmd_.q_rad[static_cast<size_t>(j)] =
            from[static_cast<size_t>(j)] + u * (q[static_cast<size_t>(j)] - from[static_cast<size_t>(j)]);
      rig_.cycle(cmd_, frame_);
    }
    for (int i = 0; i < n_settle; ++i) rig_.cycle(cmd_, frame_);
    Window w;
    w.q_sum.assign(static_cast<size_t>(m_.nq()), 0.0);
    uint32_t flags_seen = 0;
    for (int i = 0; i < n_meas; ++i) {
      rig_.cycle(cmd_, frame_);
      const CurrentCounts& c = frame_.current;
      flags_seen |= c.flags;
      if (c.flags == 0 && c.n_channels >= n_ch_ && (!have_seq_ || c.seq != last_seq_ || c.t_rx_ns != last_cur_rx_)) {
        have_seq_ = true;
        last_seq_ = c.seq;
        last_cur_rx_ = c.t_rx_ns;
        ++w.n_cur;
        for (int k = 0; k < n_ch_; ++k) {
          const double v = c.counts[static_cast<size_t>(k)];
          w.sum[static_cast<size_t>(k)] += v;
          w.sum2[static_cast<size_t>(k)] += v * v;
          if (c.counts[static_cast<size_t>(k)] == 0) ++w.zeros[static_cast<size_t>(k)];
        }
      }
      const ImuReading& imu = frame_.imu;
      if (imu.flags == 0 && imu.t_rx_ns != last_imu_rx_) {
        last_imu_rx_ = imu.t_rx_ns;
        ++w.n_imu;
        w.accel_sum += Eigen::Vector3d(imu.accel_mps2[0], imu.accel_mps2[1], imu.accel_mps2[2]);
      }
      const JointFeedback& jf = frame_.joints;
      if (o_.use_joint_feedback && jf.flags == 0 && jf.n_joints == m_.nq()) {
        ++w.n_q;
        for (int j = 0; j < m_.nq(); ++j) w.q_sum[static_cast<size_t>(j)] += jf.q_rad[static_cast<size_t>(j)];
      }
    }
    if (w.n_cur == 0) {
      std::string why = "is the current board connected?";
      if (flags_seen & kSampleOutOfRange) why = "a channel at full scale (a servo stalled against something?)";
      else if (flags_seen & kSampleCorrupt) why = "every frame rejected (the link: see poised's link line)";
      else if (flags_seen & kSampleStale) why = "every sample stale (the board stopped sending?)";
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f", measure_s);
      throw std::runtime_error(std::string("no good current sample in ") + buf + " s: " + why);
    }
    return w;
  }

  // The angles the model evaluates: measured where the driver reports them, else commanded.
  std::vector<double> angles(const Window& w) const {
    std::vector<double> q(static_cast<size_t>(m_.nq()));
    for (int j = 0; j < m_.nq(); ++j)
      q[static_cast<size_t>(j)] = w.n_q > 0 ? w.q_sum[static_cast<size_t>(j)] / w.n_q : cmd_.q_rad[static_cast<size_t>(j)];
    return q;
  }

  // |gravity torque| on each channel's joint, the pelvis held at R_WP (a stand).
  std::vector<double> channel_torque_Nm(const std::vector<double>& q, const Eigen::Matrix3d& R_WP) {
    std::vector<double> tau(static_cast<size_t>(m_.nq()));
    model::gravity_torque(m_, data_, q, R_WP, model::Support::kNone, tau);
    std::vector<double> out(static_cast<size_t>(n_ch_));
    for (int c = 0; c < n_ch_; ++c)
      out[static_cast<size_t>(c)] = std::abs(tau[static_cast<size_t>(m_.current_channels[static_cast<size_t>(c)].joint)]);
    return out;
  }

  double amps(int c, double mean_counts) const {
    const model::CurrentSenseCalibration& cs = m_.current_sense;
    est::ChannelCalibration chain;  // the nominal chain with this channel's measured offset
    chain.adc_bits = cs.adc_bits;
    chain.vref_V = cs.vref_V;
    chain.gain_V_per_V = cs.gain_V_per_V;
    chain.shunt_ohm = cs.shunt_ohm;
    chain.offset_counts = offset_[static_cast<size_t>(c)];
    return chain.amps(mean_counts);
  }

  static Eigen::Matrix3d stand_R(const std::array<double, 3>& rpy) {
    return model::rotation_from_rpy(Eigen::Vector3d(rpy[0], rpy[1], rpy[2]));
  }

  void offsets(CalibrationResult& r) {
    std::fprintf(stderr, "poise-calibrate: 1/4 zero offsets\n");
    rig_.prepare({true, {0, 0, 0},
                  "Put the robot in its stand, pelvis level, feet clear of the floor."});
    hold(zero_pose(), 0.05);
    rig_.prepare({false, {0, 0, 0},
                  "Switch the servos' supply off; keep the current-sense board powered."});
    const Window w = hold(zero_pose(), o_.offset_s);
    offset_.fill(0.0);
    for (int c = 0; c < n_ch_; ++c) {
      ChannelResult& cr = r.channels[static_cast<size_t>(c)];
      // The ADC floors: a count c stands for the middle of its step, c + 0.5.
      cr.offset_counts = w.mean(c) + 0.5;
      cr.noise_counts = w.sd(c);
      cr.zero_share = static_cast<double>(w.zeros[static_cast<size_t>(c)]) / w.n_cur;
      offset_[static_cast<size_t>(c)] = cr.offset_counts;
      // At the ADC's floor the offset is at most half a count and not measurable: the fitted
      // idle current (step 2) absorbs the difference, and a channel whose offset lies well below
      // the floor shows as a negative idle current there.
      cr.at_floor = cr.zero_share > o_.max_offset_zero_share;
      if (cr.noise_counts > o_.max_offset_noise_counts) {
        std::ostringstream why;
        why << std::setprecision(3) << "its zero reading spreads by " << cr.noise_counts
            << " counts (one sigma; limit " << o_.max_offset_noise_counts
            << "): the servos' supply was not off, or the channel picks up noise";
        cr.refused = why.str();
      }
    }
    std::fprintf(stderr, "poise-calibrate:   %d samples a channel\n", w.n_cur);
  }

  void torque_constants(CalibrationResult& r) {
    std::fprintf(stderr, "poise-calibrate: 2/4 torque constants and idle currents\n");
    const std::array<double, 3> level{0, 0, 0};
    rig_.prepare({true, level, "Switch the servos' supply on. The legs will move through 11 poses."});
    // hip pitch, knee, ankle pitch, hip roll out, ankle roll out (rad): each sensed joint's
    // gravity torque spans from about 0 to its largest in a stand.
    const std::vector<std::array<double, 5>> poses = {
        {0.0, 0.0, 0.0, 0.0, 0.0},     {-0.5, 0.0, 0.0, 0.0, 0.0},   {-0.9, 0.4, 0.0, 0.0, 0.0},
        {0.4, 0.0, 0.0, 0.0, 0.0},     {-0.3, 1.2, 0.0, 0.0, 0.0},   {0.0, 0.8, 0.9, 0.0, 0.0},
        {0.0, 0.0, -1.0, 0.0, 0.0},    {0.0, 0.0, 1.0, 0.0, 0.0},    {0.0, 0.0, 0.0, 0.2, 0.5},
        {0.0, 0.0, 0.0, 0.45, 0.55},   {-0.6, 0.6, 0.6, 0.3, -0.5}};
    const Eigen::Matrix3d R_WP = stand_R(level);
    struct PoseReading {
      std::vector<double> q;       // measured angles, or the commanded ones
      std::vector<double> i_A;     // per channel
      std::vector<bool> clipped;   // per channel: read mostly as 0 (below its range)
    };
    std::vector<PoseReading> readings;
    bool measured_angles = true;
    for (const auto& p : poses) {
      const Window w = hold(leg_pose(p[0], p[1], p[2], p[3], p[4]), o_.measure_s);
      PoseReading pr{angles(w), {}, {}};
      measured_angles = measured_angles && w.n_q > 0;
      for (int c = 0; c < n_ch_; ++c) {
        pr.i_A.push_back(amps(c, w.mean(c)));
        // A pose whose current the channel reads mostly as 0 is below its range: the mean count
        // is not the current's, so the pose does not enter the fit.
        pr.clipped.push_back(w.zeros[static_cast<size_t>(c)] > o_.max_offset_zero_share * w.n_cur);
      }
      readings.push_back(std::move(pr));
    }
    // Every channel's points for a servo compliance c (rad per N·m): where the driver reports no
    // angles (the SSC-32), each joint stands where the servo's stiffness lets gravity put it,
    // q = q_commanded − c·tau(q), not where it was commanded.
    std::vector<std::vector<double>> x, y;
    std::vector<double> tau_max;
    double play_rad = 0.0;  // and a fixed lag of the gear play and dead band, with the torque
    const auto points = [&](double c_rad_per_Nm) {
      x.assign(static_cast<size_t>(n_ch_), {});
      y.assign(static_cast<size_t>(n_ch_), {});
      tau_max.assign(static_cast<size_t>(n_ch_), 0.0);
      std::vector<double> tau_all(static_cast<size_t>(m_.nq()));
      for (const PoseReading& pr : readings) {
        std::vector<double> q = pr.q;
        for (int it = 0; it < 4 && (c_rad_per_Nm > 0 || play_rad > 0); ++it) {
          model::gravity_torque(m_, data_, q, R_WP, model::Support::kNone, tau_all);
          for (int j = 0; j < m_.nq(); ++j) {
            const double t = tau_all[static_cast<size_t>(j)];
            q[static_cast<size_t>(j)] =
                pr.q[static_cast<size_t>(j)] - c_rad_per_Nm * t - play_rad * std::tanh(t / 0.02);
          }
        }
        const std::vector<double> tau = channel_torque_Nm(q, R_WP);
        for (int c = 0; c < n_ch_; ++c) {
          tau_max[static_cast<size_t>(c)] = std::max(tau_max[static_cast<size_t>(c)], tau[static_cast<size_t>(c)]);
          if (pr.clipped[static_cast<size_t>(c)]) continue;
          x[static_cast<size_t>(c)].push_back(tau[static_cast<size_t>(c)]);
          y[static_cast<size_t>(c)].push_back(pr.i_A[static_cast<size_t>(c)]);
        }
      }
      double misfit = 0;  // what the lines leave unexplained, summed over the loaded channels
      for (int c = 0; c < n_ch_; ++c) {
        if (tau_max[static_cast<size_t>(c)] < o_.min_torque_span_Nm) continue;
        misfit += 1.0 - fit_line(x[static_cast<size_t>(c)], y[static_cast<size_t>(c)]).r_squared;
      }
      return misfit;
    };
    double compliance = 0.0, best_play = 0.0;
    if (!measured_angles) {
      // The compliance that makes currents and torques most nearly lines (golden section), for
      // each play on a grid; the best pair.
      double best = 1e300;
      for (int k = 0; k <= 8; ++k) {
        play_rad = 0.0025 * k;
        double lo = 0.0, hi = o_.max_compliance_rad_per_Nm;
        const double g = 0.5 * (std::sqrt(5.0) - 1.0);
        double a = hi - g * (hi - lo), b = lo + g * (hi - lo), fa = points(a), fb = points(b);
        for (int it = 0; it < 30; ++it) {
          if (fa < fb) {
            hi = b, b = a, fb = fa, a = hi - g * (hi - lo), fa = points(a);
          } else {
            lo = a, a = b, fa = fb, b = lo + g * (hi - lo), fb = points(b);
          }
        }
        const double c = 0.5 * (lo + hi), f = points(c);
        if (f < best) best = f, compliance = c, best_play = play_rad;
      }
    }
    play_rad = best_play;
    points(compliance);
    r.servo_play_rad = best_play;
    r.servo_compliance_rad_per_Nm = compliance;
    r.measured_angles = measured_angles;
    for (int c = 0; c < n_ch_; ++c) {
      ChannelResult& cr = r.channels[static_cast<size_t>(c)];
      cr.line = fit_line(x[static_cast<size_t>(c)], y[static_cast<size_t>(c)]);
      if (tau_max[static_cast<size_t>(c)] < o_.min_torque_span_Nm) {
        std::ostringstream why;
        why << "gravity loads " << cr.short_name << " by at most " << std::setprecision(2)
            << tau_max[static_cast<size_t>(c)]
            << " N·m in a stand; the description's K and idle current are kept";
        cr.not_fitted_why = why.str();
        continue;
      }
      if (cr.line.n < 5 || cr.line.x_span < o_.min_torque_span_Nm) {
        cr.refused = std::to_string(cr.clipped_poses) +
                     " poses read 0 (the channel is blind below some current: its amplifier's "
                     "offset lies below the ADC's range); too few left to fit";
        continue;
      }
      cr.fitted = true;
      cr.K_Nm_per_A = cr.line.b > 0 ? 1.0 / cr.line.b : 0.0;
      cr.idle_A = cr.line.a;
      cr.k_rel_se = cr.line.b > 0 ? cr.line.se_b / cr.line.b : 1e9;
      if (!cr.refused.empty()) continue;
      const double K0 = m_.current_sense.torque_constant_Nm_per_A;
      std::ostringstream why;
      why << std::setprecision(3);
      if (!(cr.line.b > 0)) {
        why << "current does not rise with the gravity torque (slope " << cr.line.b << " A/N·m)";
      } else if (cr.line.r_squared < o_.min_r_squared) {
        why << "current against |gravity torque| is no line: R² " << cr.line.r_squared << " < "
            << o_.min_r_squared;
      } else if (cr.k_rel_se > o_.max_k_rel_se) {
        why << "K uncertain by " << 100 * cr.k_rel_se << " % (limit " << 100 * o_.max_k_rel_se << " %)";
      } else if (cr.K_Nm_per_A < 0.2 * K0 || cr.K_Nm_per_A > 5 * K0) {
        why << "K " << cr.K_Nm_per_A << " N·m/A is implausible beside the nominal " << K0;
      } else if (cr.idle_A < -0.02) {
        why << "the fitted idle current is " << cr.idle_A << " A: the channel reads low by that much";
        if (cr.at_floor) {
          why << " (it read 0 at zero current: its amplifier's offset lies below the ADC's range, "
                 "so small currents read 0)";
        } else {
          why << " (a wiring fault or a changed offset)";
        }
      }
      cr.refused = why.str();
    }
  }

  void imu_mount(CalibrationResult& r) {
    std::fprintf(stderr, "poise-calibrate: 3/4 IMU mounting\n");
    // Upright, on its back, on its front, on its left side, on its right side: gravity in five
    // directions of the board, far enough apart to separate a bias from the rotation.
    struct Orientation {
      std::array<double, 3> rpy;
      const char* how;
    };
    const std::array<Orientation, 5> poses = {{
        {{0, 0, 0}, "Stand the robot upright in its stand (pelvis level)."},
        {{0, -kPi / 2, 0}, "Lay the robot on its back on a level floor."},
        {{0, kPi / 2, 0}, "Lay the robot on its front on a level floor."},
        {{-kPi / 2, 0, 0}, "Lay the robot on its left side on a level floor."},
        {{kPi / 2, 0, 0}, "Lay the robot on its right side on a level floor."},
    }};
    std::vector<Eigen::Vector3d> u, f;
    for (const Orientation& o : poses) {
      rig_.prepare({true, o.rpy, o.how});
      const Window w = hold(zero_pose(), o_.measure_s);
      if (w.n_imu == 0) {
        r.imu_refused = "no IMU sample arrived: is the IMU connected?";
        return;
      }
      const std::vector<double> q = angles(w);
      model::forward_kinematics(m_, data_, q);
      const Eigen::Matrix3d R_WI = stand_R(o.rpy) * data_.X_PL[static_cast<size_t>(m_.imu_link)].R;
      u.push_back(R_WI.transpose() * Eigen::Vector3d::UnitZ());
      f.push_back(w.accel_sum / w.n_imu);
    }
    r.imu_poses = static_cast<int>(u.size());
    r.imu = fit_mount(u, f);
    if (!r.imu.ok) {
      r.imu_refused = "the five orientations do not determine the mounting (too alike)";
    } else if (r.imu.rms_residual_mps2 > o_.max_imu_residual_mps2) {
      std::ostringstream why;
      why << std::setprecision(3) << "gravity fits the orientations only to " << r.imu.rms_residual_mps2
          << " m/s² RMS (limit " << o_.max_imu_residual_mps2
          << "): the robot was not where the step asked, or moved";
      r.imu_refused = why.str();
    }
  }

  void servo_signs(CalibrationResult& r) {
    std::fprintf(stderr, "poise-calibrate: 4/4 servo signs\n");
    // Tilted back and to the side: gravity's torque on every leg joint then changes with the
    // joint's angle, differently for +delta and -delta. Each joint moves about 0 with the others
    // at 0, so a reversed servo (which turns to -q) stays within its travel and leaves the
    // other joints' tests alone. The hip yaws move the leg about its own line when it is
    // straight; they are checked in a second pass with that leg's knee bent, once the knee is
    // known to turn as described.
    const std::array<double, 3> tilt{0.4, -0.6, 0.0};
    rig_.prepare({true, tilt, "Tilt the stand: pelvis about 35 degrees back and 25 degrees to the right."});
    const Eigen::Matrix3d R_WP = stand_R(tilt);
    r.signs.resize(static_cast<size_t>(m_.nq()));
    for (int j = 0; j < m_.nq(); ++j) r.signs[static_cast<size_t>(j)] = check_sign(r, j, zero_pose(), R_WP);
    for (int s = 0; s < 2; ++s) {
      const model::Leg& L = m_.legs[static_cast<size_t>(s)];
      const int yaw = L.q[model::kHipYaw], knee = L.q[model::kKnee];
      const SignResult& k = r.signs[static_cast<size_t>(knee)];
      if (r.signs[static_cast<size_t>(yaw)].checked || !k.checked || !k.why.empty()) continue;
      std::vector<double> base = zero_pose();
      base[static_cast<size_t>(knee)] = 0.6;
      r.signs[static_cast<size_t>(yaw)] = check_sign(r, yaw, within_limits(base), R_WP);
    }
    hold(zero_pose(), 0.05);
  }

  SignResult check_sign(const CalibrationResult& r, int j, const std::vector<double>& base,
                        const Eigen::Matrix3d& R_WP) {
    SignResult s;
    s.joint = m_.joints[static_cast<size_t>(j)].name;
    std::vector<double> qp = base, qm = base;
    qp[static_cast<size_t>(j)] += o_.sign_delta_rad;
    qm[static_cast<size_t>(j)] -= o_.sign_delta_rad;
    qp = within_limits(qp);
    qm = within_limits(qm);
    const std::vector<double> tp = channel_torque_Nm(qp, R_WP), tm = channel_torque_Nm(qm, R_WP);
    double pred2 = 0;
    std::vector<double> pred(static_cast<size_t>(n_ch_));
    for (int c = 0; c < n_ch_; ++c) {
      const ChannelResult& cr = r.channels[static_cast<size_t>(c)];
      const double K = cr.fitted && cr.K_Nm_per_A > 0 ? cr.K_Nm_per_A : m_.current_sense.torque_constant_Nm_per_A;
      pred[static_cast<size_t>(c)] = (tp[static_cast<size_t>(c)] - tm[static_cast<size_t>(c)]) / K;
      pred2 += pred[static_cast<size_t>(c)] * pred[static_cast<size_t>(c)];
    }
    s.predicted_A = std::sqrt(pred2);
    if (s.predicted_A < 0.01) {
      s.why = "gravity hardly changes with this joint in a stand (" +
              std::to_string(static_cast<int>(std::lround(1000 * s.predicted_A))) +
              " mA predicted): not checked";
      return s;
    }
    const Window wp = hold(qp, o_.measure_s);
    const Window wm = hold(qm, o_.measure_s);
    hold(base, 0.01);
    double dot = 0;
    for (int c = 0; c < n_ch_; ++c)
      dot += (amps(c, wp.mean(c)) - amps(c, wm.mean(c))) * pred[static_cast<size_t>(c)];
    s.agreement = dot / pred2;
    s.checked = true;
    if (s.agreement < -0.5) {
      s.why = "reversed: the joint moved the other way (set its sign to " +
              std::to_string(-m_.joints[static_cast<size_t>(j)].sign) + " in the robot YAML)";
    } else if (s.agreement < 0.5 || s.agreement > 2.5) {
      std::ostringstream why;
      why << std::setprecision(2) << "the response was " << s.agreement
          << " times the model's prediction: the joint did not move as commanded, or something "
             "else loaded it";
      s.why = why.str();
    }
    return s;
  }

  const model::RobotModel& m_;
  Rig& rig_;
  ProcedureOptions o_;
  model::RobotData data_;
  JointCommand cmd_{};
  SensorFrame frame_{};
  int n_ch_ = 0;
  std::array<double, kMaxCurrentChannels> offset_{};
  bool have_seq_ = false;
  uint32_t last_seq_ = 0;
  int64_t last_cur_rx_ = 0, last_imu_rx_ = -1;
};

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

}  // namespace

bool CalibrationResult::trusted() const { return first_refusal().empty(); }

std::string CalibrationResult::first_refusal() const {
  for (const ChannelResult& c : channels)
    if (!c.refused.empty())
      return "current channel " + std::to_string(c.channel) + " (" + c.short_name + ", " + c.joint + "): " + c.refused;
  if (!imu_refused.empty()) return "imu: " + imu_refused;
  for (const SignResult& s : signs)
    if (s.checked && !s.why.empty()) return "joint " + s.joint + ": servo sign: " + s.why;
  return "";
}

CalibrationResult run_calibration(const model::RobotModel& model, Rig& rig,
                                  const ProcedureOptions& opt) {
  Procedure p(model, rig, opt);
  return p.run();
}

std::string calibration_yaml(const model::RobotModel& model, const CalibrationResult& r) {
  std::ostringstream y;
  y << "# " << model.robot_name << "'s measured calibration, written by poise-calibrate "
    << "(docs/robot-setup.md).\n"
    << "# The robot YAML names this file (calibration:); robot_model.cpp is its one reader.\n"
    << "robot: " << model.robot_name << "\n"
    << "current_channels:\n";
  for (const ChannelResult& c : r.channels) {
    y << "  - channel: " << c.channel << "\n"
      << "    joint: " << c.joint << "\n"
      << "    offset_counts: " << num(c.offset_counts) << "\n"
      << "    noise_counts: " << num(c.noise_counts) << "\n";
    if (c.fitted) {
      y << "    torque_constant_Nm_per_A: " << num(c.K_Nm_per_A) << "\n"
        << "    idle_A: " << num(std::max(0.0, c.idle_A)) << "\n"
        << "    fit: {poses: " << c.line.n << ", torque_span_Nm: " << num(c.line.x_span)
        << ", rms_residual_A: " << num(c.line.rms_residual) << ", k_rel_se: " << num(c.k_rel_se)
        << ", r_squared: " << num(c.line.r_squared) << "}\n";
    } else {
      y << "    # K and idle_A not fitted: " << c.not_fitted_why << "\n";
    }
  }
  if (r.imu.ok) {
    const Eigen::Vector3d rpy = model::rpy_from_rotation(r.imu.R_IS);
    y << "imu:\n"
      << "  mount_rpy_rad: [" << num(rpy.x()) << ", " << num(rpy.y()) << ", " << num(rpy.z())
      << "]   # the board's axes in the imu link: v_link = R(rpy) v_board\n"
      << "  fit: {poses: " << r.imu_poses << ", gravity_residual_mps2: " << num(r.imu.rms_residual_mps2)
      << "}\n";
  }
  y << "servo_signs_checked: [";
  bool first = true;
  for (const SignResult& s : r.signs) {
    if (!s.checked || !s.why.empty()) continue;
    y << (first ? "" : ", ") << s.joint;
    first = false;
  }
  y << "]\n";
  return y.str();
}

std::string calibration_json(const model::RobotModel& model, const CalibrationResult& r) {
  nlohmann::json j;
  j["robot"] = model.robot_name;
  j["trusted"] = r.trusted();
  j["first_refusal"] = r.first_refusal();
  j["measured_joint_angles"] = r.measured_angles;
  j["servo_compliance_rad_per_Nm"] = r.servo_compliance_rad_per_Nm;
  j["servo_play_rad"] = r.servo_play_rad;
  for (const ChannelResult& c : r.channels) {
    nlohmann::json e{{"channel", c.channel},        {"joint", c.joint},
                     {"short", c.short_name},       {"offset_counts", c.offset_counts},
                     {"noise_counts", c.noise_counts}, {"zero_share", c.zero_share},
                     {"at_adc_floor", c.at_floor},  {"clipped_poses", c.clipped_poses},
                     {"fitted", c.fitted},          {"refused", c.refused}};
    if (c.fitted) {
      e["torque_constant_Nm_per_A"] = c.K_Nm_per_A;
      e["idle_A"] = c.idle_A;
      e["k_rel_se"] = c.k_rel_se;
      e["r_squared"] = c.line.r_squared;
      e["rms_residual_A"] = c.line.rms_residual;
      e["torque_span_Nm"] = c.line.x_span;
      e["poses"] = c.line.n;
    } else {
      e["not_fitted"] = c.not_fitted_why;
    }
    j["current_channels"].push_back(e);
  }
  nlohmann::json imu{{"ok", r.imu.ok}, {"refused", r.imu_refused}, {"poses", r.imu_poses}};
  if (r.imu.ok) {
    const Eigen::Vector3d rpy = model::rpy_from_rotation(r.imu.R_IS);
    imu["mount_rpy_rad"] = {rpy.x(), rpy.y(), rpy.z()};
    imu["accel_bias_mps2"] = {r.imu.bias_mps2.x(), r.imu.bias_mps2.y(), r.imu.bias_mps2.z()};
    imu["g_mps2"] = r.imu.g_mps2;
    imu["rms_residual_mps2"] = r.imu.rms_residual_mps2;
  }
  j["imu"] = imu;
  for (const SignResult& s : r.signs) {
    j["servo_signs"].push_back({{"joint", s.joint},
                                {"checked", s.checked},
                                {"agreement", s.agreement},
                                {"predicted_A", s.predicted_A},
                                {"note", s.why}});
  }
  return j.dump(2) + "\n";
}

}  // namespace poise::calib
