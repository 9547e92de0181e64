#include "policy/balance/capture_step.hpp"

#include <algorithm>
#include <cmath>

#include "estimators/model/gravity.hpp"
#include "estimators/model/kinematics.hpp"
#include "estimators/model/leg_ik.hpp"
#include "rt/config_error.hpp"

namespace poise::policy {

namespace {

constexpr double kPi = 3.141592653589793;

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// The body's tilt as a rotation of the pelvis in G: pitch about +y (top forwards), then roll
// about +x (top to the right), the URDF's joint senses (imu_axes.hpp).
Eigen::Matrix3d tilt_rotation(double pitch_rad, double roll_rad) {
  return model::rotation_about(Eigen::Vector3d::UnitY(), pitch_rad) *
         model::rotation_about(Eigen::Vector3d::UnitX(), roll_rad);
}

}  // namespace

const char* to_string(StepPhase p) {
  switch (p) {
    case StepPhase::kIdle:
      return "idle";
    case StepPhase::kSwing:
      return "swing";
    case StepPhase::kLanding:
      return "landing";
    case StepPhase::kShift:
      return "shift";
    case StepPhase::kSwingBack:
      return "swing_back";
    case StepPhase::kShiftBack:
      return "shift_back";
    case StepPhase::kDone:
      return "done";
  }
  return "?";
}

CaptureStep::CaptureStep(const model::RobotModel& robot, const PolicyJoints& pj,
                         const StepSettings& s, double servo_speed_radps, bool use_currents)
    : robot_(robot),
      pj_(pj),
      s_(s),
      use_currents_(use_currents),
      servo_speed_radps_(servo_speed_radps),
      data_(model::make_robot_data(robot_)),
      q_model_(static_cast<size_t>(robot.nq()), 0.0) {
  for (int leg = 0; leg < 2; ++leg)
    for (int slot = 0; slot < model::kLegJoints; ++slot) {
      const int j = robot.legs[leg].q[slot];
      const int k = pj.index(robot.joints[j].name);
      if (k < 0)
        throw ConfigError(robot.yaml_path, "joints",
                          "robot model joint " + robot.joints[j].name + " unknown to the policy");
      pj_index_[leg][slot] = k;
    }
  // The standing geometry.
  if (robot.nq() > kMaxJoints)
    throw ConfigError(robot.yaml_path, "joints", "more joints than the policy's JointVec holds");
  for (int i = 0; i < robot.nq(); ++i) {
    const int k = pj.index(robot.joints[i].name);
    model_to_pj_[i] = k;
    q_model_[i] = k >= 0 ? pj.standing_rad[k] : 0.0;
  }
  model::forward_kinematics(robot, data_, q_model_);
  model::center_of_mass(robot, data_);
  std::array<Vec3, 2> ankle_P, sole_P;
  for (int leg = 0; leg < 2; ++leg) {
    const model::Pose& X_PF = data_.X_PL[static_cast<size_t>(robot.legs[leg].foot)];
    ankle_P[leg] = X_PF.p;
    sole_P[leg] = X_PF * robot.legs[leg].p_F_sole;
  }
  sole_F_ = robot.legs[kLegLeft].p_F_sole;
  const Vec3 origin_P = 0.5 * (sole_P[0] + sole_P[1]);
  for (int leg = 0; leg < 2; ++leg) {
    ankle0_G_[leg] = ankle_P[leg] - origin_P;
    sole0_G_[leg] = sole_P[leg] - origin_P;
  }
  pelvis0_G_ = -origin_P;
  com0_G_ = data_.p_P_com - origin_P;
  z_com_ = com0_G_.z();
  if (!(z_com_ > 0.05))
    throw ConfigError(robot.yaml_path, "poses.standing", "the centre of mass is not above the soles");
  omega_ = std::sqrt(model::kGravity_m_s2 / z_com_);
  mass_kg_ = robot.mass_kg;
  sup_lo_ = Vec3(1e9, 1e9, 0), sup_hi_ = Vec3(-1e9, -1e9, 0);
  for (int leg = 0; leg < 2; ++leg) {
    const Vec3 half(0.5 * robot.legs[leg].sole_length_m, 0.5 * robot.legs[leg].sole_width_m, 0);
    sup_lo_ = sup_lo_.cwiseMin(sole0_G_[leg] - half);
    sup_hi_ = sup_hi_.cwiseMax(sole0_G_[leg] + half);
  }
  sup_lo_.z() = sup_hi_.z() = 0;
  reset();
}

void CaptureStep::reset() {
  ref_ = TiltReference{};
  ref_s_ = 0;
  phase_ = StepPhase::kIdle;
  t_phase_s_ = 0;
  q_hold_ = pj_.standing_rad;
  cp_ = CapturePoint{};
}

void CaptureStep::track_standing(const Estimate& est, double dt_s) {
  ref_.track(est, dt_s, 0.5);
  ref_s_ += dt_s;
}

double CaptureStep::tilt_pitch(const Estimate& est) const {
  return use_truth_ ? truth_.pitch_rad : pitch_tilt_rad(est) - ref_.pitch_rad;
}

double CaptureStep::tilt_roll(const Estimate& est) const {
  return use_truth_ ? truth_.roll_rad : roll_tilt_rad(est) - ref_.roll_rad;
}

bool CaptureStep::check(const Estimate& est) {
  const double th = tilt_pitch(est);
  const double ph = tilt_roll(est);
  CapturePoint cp;
  if (use_truth_) {
    cp.cx_m = truth_.com_x_m, cp.cy_m = truth_.com_y_m;
    cp.x_m = cp.cx_m + truth_.com_vx_mps / omega_;
    cp.y_m = cp.cy_m + truth_.com_vy_mps / omega_;
  } else {
    cp.cx_m = com0_G_.x() + z_com_ * std::sin(th);
    cp.cy_m = com0_G_.y() - z_com_ * std::sin(ph);
    const double vx = z_com_ * std::cos(th) * pitch_rate_radps(est);
    const double vy = -z_com_ * std::cos(ph) * roll_rate_radps(est);
    cp.x_m = cp.cx_m + vx / omega_;
    cp.y_m = cp.cy_m + vy / omega_;
  }
  if (use_currents_ && est.push_active && !use_truth_) {
    // The push still acting: its torque for push_horizon_s more, as momentum about the soles.
    const double k = s_.push_horizon_s / (mass_kg_ * z_com_ * omega_);
    cp.x_m += est.sagittal_dir * finite_or_zero(est.sagittal_Nm) * k;
    cp.y_m += est.coronal_dir * finite_or_zero(est.coronal_Nm) * k;
  }
  const double ox = std::max({0.0, cp.x_m - sup_hi_.x(), sup_lo_.x() - cp.x_m});
  const double oy = std::max({0.0, cp.y_m - sup_hi_.y(), sup_lo_.y() - cp.y_m});
  cp.beyond_m = std::hypot(ox, oy);
  cp_ = cp;
  // No step before the standing tilt is known (a second of standing): the capture point is taken
  // against it.
  if (use_truth_ && truth_.step_now) return ref_s_ >= kRefSettle_s;
  return ref_s_ >= kRefSettle_s && cp.beyond_m > s_.recoverable_m;
}

CaptureStep::Vec3 CaptureStep::plan_landing(const CapturePoint& cp, double t_left_s) const {
  // Where ξ will be at touchdown: it runs away from the centre of pressure (at the edge of the
  // soles it left) as e^{ω t}.
  const double px = std::clamp(cp.x_m, sup_lo_.x(), sup_hi_.x());
  const double py = std::clamp(cp.y_m, sup_lo_.y(), sup_hi_.y());
  const double grow = std::exp(omega_ * std::max(0.0, t_left_s));
  const double xi_x = px + (cp.x_m - px) * grow, xi_y = py + (cp.y_m - py) * grow;
  const Vec3& home = sole0_G_[swing_];
  Vec3 land = home;
  if (xi_x > sup_hi_.x()) land.x() = std::max(home.x(), xi_x + s_.margin_m);
  if (xi_x < sup_lo_.x()) land.x() = std::min(home.x(), xi_x - s_.margin_m);
  const double side = swing_ == kLegLeft ? 1.0 : -1.0;  // +y for the left foot
  if (side * xi_y > side * (side > 0 ? sup_hi_.y() : sup_lo_.y()))
    land.y() = side > 0 ? std::max(home.y(), xi_y + s_.margin_m)
                        : std::min(home.y(), xi_y - s_.margin_m);
  Vec3 d = land - home;
  d.z() = 0;
  const double n = d.norm();
  if (n > s_.max_step_m) d *= s_.max_step_m / n;
  land = home + d;
  // No crossing: the stepping sole stays on its own side of the stance sole.
  const double y_min_apart = sole0_G_[stance_].y() + side * s_.min_width_m;
  if (side * (land.y() - y_min_apart) < 0) land.y() = y_min_apart;
  return land;
}

bool CaptureStep::solve_leg(int leg, const model::Pose& X_PF, JointVec& q_d) {
  model::LegAngles q{};
  const model::IkStatus st = model::leg_inverse(robot_, leg, X_PF, q, model::KneeBranch::kForward);
  if (st != model::IkStatus::kOk && st != model::IkStatus::kSingular) {
    ++ik_failures_;
    for (int slot = 0; slot < model::kLegJoints; ++slot)
      q_d[pj_index_[leg][slot]] = q_hold_[pj_index_[leg][slot]];
    return false;
  }
  for (int slot = 0; slot < model::kLegJoints; ++slot) {
    const int k = pj_index_[leg][slot];
    q_d[k] = q_hold_[k] = q[slot];
  }
  return true;
}

bool CaptureStep::solve_leg_quiet(int leg, const model::Pose& X_PF, JointVec& q_d) {
  model::LegAngles q{};
  const model::IkStatus st = model::leg_inverse(robot_, leg, X_PF, q, model::KneeBranch::kForward);
  if (st != model::IkStatus::kOk && st != model::IkStatus::kSingular) return false;
  for (int slot = 0; slot < model::kLegJoints; ++slot) {
    const int k = pj_index_[leg][slot];
    q_d[k] = q_hold_[k] = q[slot];
  }
  return true;
}

bool CaptureStep::solve_legs(const Vec3& p_GP, double pitch_rad, double roll_rad,
                             const Vec3 a_G[2], JointVec& q_d) {
  const Eigen::Matrix3d R_PG = tilt_rotation(pitch_rad, roll_rad).transpose();
  bool ok = true;
  for (int leg = 0; leg < 2; ++leg) {
    model::Pose X_PF;
    X_PF.R = R_PG;  // flat on the floor
    X_PF.p = R_PG * (a_G[leg] - p_GP);
    ok = solve_leg(leg, X_PF, q_d) && ok;
  }
  return ok;
}

CaptureStep::Vec3 CaptureStep::pelvis_over(const Vec3 a_G[2], double x_m, double y_m, double z_m,
                                           JointVec& q_scratch) {
  // Start from the standing offset between pelvis and COM, then correct by the model's COM for
  // the legs as solved (a stepped leg moves the COM by a few centimetres).
  Vec3 p(x_m - (com0_G_.x() - pelvis0_G_.x()), y_m - (com0_G_.y() - pelvis0_G_.y()), z_m);
  const JointVec hold = q_hold_;
  for (int it = 0; it < 2; ++it) {
    solve_legs(p, 0, 0, a_G, q_scratch);
    for (int i = 0; i < robot_.nq(); ++i) {
      const int k = model_to_pj_[i];
      if (k >= 0) q_model_[i] = q_scratch[k];
    }
    model::forward_kinematics(robot_, data_, q_model_);
    model::center_of_mass(robot_, data_);
    const Vec3 com_G = p + data_.p_P_com;  // level pelvis: P's axes are G's
    p.x() += x_m - com_G.x();
    p.y() += y_m - com_G.y();
  }
  q_hold_ = hold;
  return p;
}

CaptureStep::Vec3 CaptureStep::centred_pelvis(const Vec3 a_G[2], JointVec& q_scratch) {
  const Vec3 mid = 0.5 * (a_G[0] + a_G[1]) + sole_F_;
  double z = pelvis0_G_.z() + 0.5 * (a_G[0].z() + a_G[1].z()) -
             0.5 * (ankle0_G_[0].z() + ankle0_G_[1].z());
  Vec3 p = pelvis_over(a_G, mid.x(), mid.y(), z, q_scratch);
  // Feet apart: the hips come down until both ankles are within reach.
  for (int leg = 0; leg < 2; ++leg) {
    const Vec3 hip = p + robot_.legs[leg].p_PH;
    const double dx = hip.x() - a_G[leg].x(), dy = hip.y() - a_G[leg].y();
    const double h2 = s_.max_reach_m * s_.max_reach_m - dx * dx - dy * dy;
    const double z_max = a_G[leg].z() - robot_.legs[leg].p_PH.z() + std::sqrt(std::max(h2, 0.0));
    z = std::min(z, z_max);
  }
  if (z < p.z()) p = pelvis_over(a_G, mid.x(), mid.y(), z, q_scratch);
  return p;
}

double CaptureStep::reach_z(const Vec3& p, const Vec3 a_G[2]) const {
  double z = p.z();
  for (int leg = 0; leg < 2; ++leg) {
    const Vec3 hip = p + robot_.legs[leg].p_PH;
    const double dx = hip.x() - a_G[leg].x(), dy = hip.y() - a_G[leg].y();
    const double h2 = s_.max_reach_m * s_.max_reach_m - dx * dx - dy * dy;
    z = std::min(z, a_G[leg].z() - robot_.legs[leg].p_PH.z() + std::sqrt(std::max(h2, 0.0)));
  }
  return z;
}

void CaptureStep::decide(const Estimate& est) {
  const CapturePoint& cp = cp_;
  const double ox = std::max({0.0, cp.x_m - sup_hi_.x(), sup_lo_.x() - cp.x_m});
  const double oy = std::max({0.0, cp.y_m - sup_hi_.y(), sup_lo_.y() - cp.y_m});
  if (oy > 0 && oy >= 0.5 * ox) {
    swing_ = cp.y_m > 0 ? kLegLeft : kLegRight;  // the leg on the side of the fall
  } else {
    const double share = std::isfinite(est.load_share_left) ? est.load_share_left : 0.5;
    swing_ = share <= 0.5 ? kLegLeft : kLegRight;  // the lighter leg
  }
  stance_ = 1 - swing_;
  swing_start_G_ = ankle0_G_[swing_];
  swing_rel_G_ = swing_rel_est_G_ = ankle0_G_[swing_] - ankle0_G_[stance_];
  // The swing's length: the servos' speed for the largest joint move to the first landing plan,
  // with the smooth profile's peak speed (1.5× the mean) and a 1/3 reserve.
  const Vec3 land = plan_landing(cp, s_.swing_min_s + s_.pre_shift_s);
  Vec3 a[2];
  a[stance_] = ankle0_G_[stance_];
  a[swing_] = land - sole_F_;
  JointVec q = q_hold_;
  solve_legs(pelvis0_G_, 0, 0, a, q);
  double dq = 0;
  for (int slot = 0; slot < model::kLegJoints; ++slot) {
    const int k = pj_index_[swing_][slot];
    dq = std::max(dq, std::abs(q[k] - pj_.standing_rad[k]));
  }
  swing_T_s_ = std::max(s_.swing_min_s, 2.0 * dq / servo_speed_radps_);
  land_G_ = land;
}

StepEvent CaptureStep::update(const Estimate& est, bool start, double dt_s, JointVec& q_d) {
  bool started = false;
  if (phase_ == StepPhase::kIdle) {
    if (!start) return StepEvent::kNone;
    decide(est);
    q_hold_ = q_d;
    phase_ = StepPhase::kSwing;
    t_phase_s_ = 0;
    ik_failures_ = 0;
    started = true;  // the first swing command in the same cycle
  } else {
    t_phase_s_ += dt_s;
  }
  const double th = tilt_pitch(est);
  const double ph = tilt_roll(est);
  StepEvent ev = started ? StepEvent::kStarted : StepEvent::kNone;
  JointVec scratch = q_d;
  switch (phase_) {
    case StepPhase::kIdle:
    case StepPhase::kDone:
      break;
    case StepPhase::kSwing: {
      // The swing's own clock starts after the weight shift (pre_shift_s; feet down until then).
      const double t_sw = std::max(0.0, t_phase_s_ - s_.pre_shift_s);
      const double s = t_sw / swing_T_s_;
      if (s < s_.replan_until) {
        // Re-planned from the current ξ, but never shorter: the torso's rate wobbles while the
        // push lasts, and a landing point that comes back makes a step that catches nothing.
        const Vec3 now = plan_landing(cp_, swing_T_s_ - t_sw + (t_phase_s_ < s_.pre_shift_s
                                                                     ? s_.pre_shift_s - t_phase_s_
                                                                     : 0.0));
        const Vec3& home = sole0_G_[swing_];
        for (int k = 0; k < 2; ++k)
          if (std::abs(now[k] - home[k]) > std::abs(land_G_[k] - home[k])) land_G_[k] = now[k];
      }
      const Vec3 target = land_G_ - sole_F_;
      // The loaded servos follow the command tens of milliseconds late (their torque falls with
      // speed), so the foot is carried early: up by a quarter of the swing, over by carry_until
      // of it, held there and put down in the last quarter.
      const double sig = smoothstep(s / s_.carry_until);
      Vec3 a = swing_start_G_ + (target - swing_start_G_) * sig;
      a.z() = swing_start_G_.z() +
              (s < 1.0 ? s_.lift_m * (smoothstep(s / 0.25) - smoothstep((s - 0.75) / 0.25))
                       : -s_.press_m);
      // The stance leg keeps its balancing command, bent by up to stance_drop_m so that the hips
      // come down and the swing foot reaches further; its ankle fixes where the pelvis is.
      model::LegAngles q_st{};
      for (int slot = 0; slot < model::kLegJoints; ++slot)
        q_st[slot] = q_d[pj_index_[stance_][slot]];
      model::Pose X_PS = model::leg_forward(robot_, stance_, q_st);
      const Eigen::Matrix3d R_PG = tilt_rotation(th, ph).transpose();
      X_PS.p += R_PG * Vec3(0, 0, s_.stance_drop_m * smoothstep(s / 0.5));
      if (s_.pre_shift_s > 0 || s_.pre_shift_m > 0) {
        // The pelvis towards the stance foot: the stance ankle moves the other way under it.
        const double side_st = stance_ == kLegLeft ? 1.0 : -1.0;
        const double w = s_.pre_shift_s > 0 ? smoothstep(t_phase_s_ / s_.pre_shift_s) : 1.0;
        X_PS.p += R_PG * Vec3(0, -side_st * s_.pre_shift_m * w, 0);
      }
      solve_leg(stance_, X_PS, q_d);
      // The swing ankle relative to the stance ankle, in G. Beyond the leg's reach it goes as far
      // towards the plan as the IK allows (bisection from the last reached point), so the foot
      // always moves towards the landing point instead of freezing at the first unreachable cycle.
      const Vec3 want = a - ankle0_G_[stance_];
      model::Pose X_PF;
      X_PF.R = R_PG;
      X_PF.p = X_PS.p + R_PG * want;
      if (solve_leg_quiet(swing_, X_PF, q_d)) {
        swing_rel_G_ = want;
      } else {
        Vec3 lo = swing_rel_G_, hi = want;
        for (int it = 0; it < 5; ++it) {
          const Vec3 mid = 0.5 * (lo + hi);
          X_PF.p = X_PS.p + R_PG * mid;
          if (solve_leg_quiet(swing_, X_PF, q_d)) lo = mid;
          else hi = mid;
        }
        swing_rel_G_ = lo;
        X_PF.p = X_PS.p + R_PG * lo;
        solve_leg(swing_, X_PF, q_d);
      }
      {
        // Where the foot is: the servos follow the command with a lag (their speed falls with
        // load), modelled as a first-order lag of servo_lag_s.
        const double a_lag = s_.servo_lag_s > 0 ? std::min(1.0, dt_s / s_.servo_lag_s) : 1.0;
        swing_rel_est_G_ += a_lag * (swing_rel_G_ - swing_rel_est_G_);
      }
      if (s >= 1.0) {
        // Touchdown: the feet where the step put them (as far as the leg reached); re-centre
        // from the pelvis's pose now.
        ankle_G_[stance_] = ankle0_G_[stance_];
        // The foot is taken where the servos have brought it, not where it was commanded:
        // both feet are on the floor now, and legs commanded further apart than they stand
        // would push one foot off it.
        if (use_truth_) {
          // The soles where they are; the ankles' offset from them as at the standing pose
          // (feet flat, not turned).
          const Vec3 d0 = (ankle0_G_[swing_] - ankle0_G_[stance_]) - (sole0_G_[swing_] - sole0_G_[stance_]);
          swing_rel_est_G_.x() = truth_.sole_x_m[swing_] - truth_.sole_x_m[stance_] + d0.x();
          swing_rel_est_G_.y() = truth_.sole_y_m[swing_] - truth_.sole_y_m[stance_] + d0.y();
        }
        ankle_G_[swing_] = ankle0_G_[stance_] + swing_rel_est_G_;
        ankle_G_[swing_].z() = swing_start_G_.z() - s_.press_m;
        for (int leg = 0; leg < 2; ++leg) foot_G_[leg] = ankle_G_[leg] + sole_F_;
        foot_G_[swing_].z() += s_.press_m;
        p_from_G_ = ankle0_G_[stance_] - tilt_rotation(th, ph) * X_PS.p;
        pitch_from_ = th, roll_from_ = ph;
        p_to_G_ = centred_pelvis(ankle_G_.data(), scratch);
        phase_ = StepPhase::kLanding;
        t_phase_s_ = 0;
        ev = StepEvent::kPlaced;
      }
      break;
    }
    case StepPhase::kLanding: {
      const double sig = smoothstep(t_phase_s_ / s_.recentre_s);
      const Vec3 p = p_from_G_ + (p_to_G_ - p_from_G_) * sig;
      solve_legs(p, pitch_from_ * (1 - sig), roll_from_ * (1 - sig), ankle_G_.data(), q_d);
      const bool still = std::abs(pitch_rate_radps(est)) < s_.still_radps &&
                         std::abs(roll_rate_radps(est)) < s_.still_radps;
      if (t_phase_s_ >= s_.recentre_s && (still || t_phase_s_ >= s_.settle_max_s)) {
        ev = still ? StepEvent::kLanded : StepEvent::kLandedTimeout;
        // The stepped foot's standing place beside the stance foot.
        back_from_G_ = ankle_G_[swing_];
        back_to_G_ = ankle0_G_[swing_] - ankle0_G_[stance_] + ankle_G_[stance_];
        Vec3 d = back_to_G_ - back_from_G_;
        d.z() = 0;
        second_step_ = d.norm() > s_.second_step_m;
        p_from_G_ = p;
        if (second_step_) {
          Vec3 a_G[2] = {ankle_G_[0], ankle_G_[1]};
          const Vec3 over = ankle_G_[stance_] + sole_F_;
          p_to_G_ = pelvis_over(a_G, over.x(), over.y(), p.z(), scratch);
          // Over the stance foot the stepped foot is further from its hip: lower if it must be.
          const double z = reach_z(p_to_G_, a_G);
          if (z < p_to_G_.z()) p_to_G_ = pelvis_over(a_G, over.x(), over.y(), z, scratch);
          phase_ = StepPhase::kShift;
        } else {
          p_to_G_ = pelvis0_G_ - ankle0_G_[stance_] + ankle_G_[stance_];
          phase_ = StepPhase::kShiftBack;
        }
        t_phase_s_ = 0;
      }
      break;
    }
    case StepPhase::kShift: {
      const double sig = smoothstep(t_phase_s_ / s_.shift_s);
      const Vec3 p = p_from_G_ + (p_to_G_ - p_from_G_) * sig;
      Vec3 a_G[2] = {ankle_G_[0], ankle_G_[1]};
      a_G[swing_].z() = back_from_G_.z() + s_.press_m * sig;  // the press eases off
      solve_legs(p, 0, 0, a_G, q_d);
      if (t_phase_s_ >= s_.shift_s) {
        back_from_G_ = a_G[swing_];
        phase_ = StepPhase::kSwingBack;
        t_phase_s_ = 0;
      }
      break;
    }
    case StepPhase::kSwingBack: {
      const double s = t_phase_s_ / s_.return_swing_s;
      const double sig = smoothstep((s - 0.1) / 0.75);
      Vec3 a_G[2] = {ankle_G_[0], ankle_G_[1]};
      a_G[swing_] = back_from_G_ + (back_to_G_ - back_from_G_) * sig;
      a_G[swing_].z() = back_to_G_.z() + (s < 1.0 ? s_.lift_m * std::sin(kPi * s) : 0.0);
      solve_legs(p_to_G_, 0, 0, a_G, q_d);
      if (s >= 1.0) {
        ankle_G_[swing_] = back_to_G_;
        foot_G_[swing_] = back_to_G_ + sole_F_;
        p_from_G_ = p_to_G_;
        p_to_G_ = pelvis0_G_ - ankle0_G_[stance_] + ankle_G_[stance_];
        phase_ = StepPhase::kShiftBack;
        t_phase_s_ = 0;
      }
      break;
    }
    case StepPhase::kShiftBack: {
      const double sig = smoothstep(t_phase_s_ / s_.shift_s);
      const Vec3 p = p_from_G_ + (p_to_G_ - p_from_G_) * sig;
      Vec3 a_G[2] = {ankle_G_[0], ankle_G_[1]};
      if (!second_step_) a_G[swing_].z() = ankle_G_[swing_].z() + s_.press_m * sig;
      solve_legs(p, 0, 0, a_G, q_d);
      if (t_phase_s_ >= s_.shift_s) {
        // The standing relation of pelvis and feet: exactly the standing joint angles.
        for (int leg = 0; leg < 2; ++leg)
          for (int slot = 0; slot < model::kLegJoints; ++slot) {
            const int k = pj_index_[leg][slot];
            q_d[k] = q_hold_[k] = pj_.standing_rad[k];
          }
        phase_ = StepPhase::kDone;
        ev = StepEvent::kDone;
      }
      break;
    }
  }
  if (phase_ == StepPhase::kDone)
    for (int leg = 0; leg < 2; ++leg)
      for (int slot = 0; slot < model::kLegJoints; ++slot) {
        const int k = pj_index_[leg][slot];
        q_d[k] = pj_.standing_rad[k];
      }
  return ev;
}

}  // namespace poise::policy
