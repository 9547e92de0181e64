#pragma once
// The capture step: when the body's capture point leaves what the feet-down response
// can hold, one leg steps to catch it, then the robot walks itself back into the standing stance.
//
// The capture point is the linear inverted pendulum's (Pratt et al. 2006): the body pivots on the
// soles as one rigid link (the servos hold their angles), so the centre of mass over the ground
// is c = c0 + z_com·(sin θ, −sin φ) and moves at v = z_com·(θ', −φ'), θ and φ the torso's pitch
// and roll against the standing tilt (imu_axes.hpp senses); ξ = c + v/ω, ω = √(g/z_com). c0,
// z_com, the soles and the support rectangle (both soles' collision boxes) come from the robot
// model at the standing pose, in the ground frame G: origin midway between the standing soles,
// axes the standing pelvis's (level), x forward, y left.
//
// With the currents (poise), a push in progress also moves the prediction: the external torque the
// estimator measures is assumed to go on for push_horizon_s, which adds its angular impulse,
// T·horizon, as Δξ = T·horizon / (M·z_com·ω) in the fall's direction (the currents see the push
// within milliseconds; the body's own motion, which the IMU sees, comes later). The IMU-only
// baseline uses ξ alone.
//
// A step starts when ξ lies beyond the support rectangle by more than recoverable_m (what the
// ankle and hip response still brings back). The stepping leg is the one on the side of the fall
// (coronal), or the less loaded one (sagittal); its landing point is the capture point predicted at
// touchdown plus margin_m beyond it, on the axes where ξ is outside, kept within max_step_m of the
// foot's standing place and at least min_width_m beside the stance foot (no leg crossing), and
// reachable (IK, shrunk towards the standing place until it is). The swing lifts the foot by
// lift_m, carries it over and presses it down press_m, flat (the sole parallel to the floor: its
// orientation in the pelvis frame is the inverse of the body's tilt), each cycle by the
// closed-form leg IK (estimators/model/leg_ik.hpp), re-planned every cycle from the current ξ;
// its length is the longer of swing_min_s and what the servos' speed needs for the largest joint
// move. The stance leg keeps its balancing command (the controller's feedback). With pre_shift_s,
// the lift waits while the pelvis moves pre_shift_m towards the stance foot, both feet down.
//
// After touchdown (landing) the pelvis is brought level and over the middle of the feet
// (recentre_s), then, once the body is still (or settle_max_s), the return: the pelvis moves over
// the stance foot (shift_s; the model's centre of mass over its sole), the stepped foot goes back
// to its standing place beside it (return_swing_s), and the pelvis comes back to the standing
// pose (shift_s) — the legs end in exactly the standing joint angles. RT-safe after construction:
// no allocation (the model's working memory is sized once).

#include <array>
#include <cstdint>
#include <vector>

#include "estimators/model/robot_data.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimate.hpp"
#include "policy/balance/imu_axes.hpp"
#include "policy/balance/policy_config.hpp"
#include "policy/balance/policy_joints.hpp"

namespace poise::policy {

// What the step is doing; kIdle: the controller owns the legs.
enum class StepPhase : uint8_t {
  kIdle = 0,
  kSwing,        // lift, carry, place (BalanceState::kStepping)
  kLanding,      // both feet down, re-centring (kLanding)
  kShift,        // return: pelvis over the stance foot (kReturning)
  kSwingBack,    // return: the stepped foot back beside it
  kShiftBack,    // return: pelvis back to the standing pose
  kDone,         // legs at the standing pose: the controller takes over
};

const char* to_string(StepPhase p);

// Events of one update (at most one a cycle).
enum class StepEvent : uint8_t { kNone = 0, kStarted, kPlaced, kLanded, kLandedTimeout, kDone };

// A body state given from outside in place of the step's own estimate: the simulator's truth, for
// poise-campaign --step-oracle, which measures what the same planner and swing could catch with a
// perfect state and no detection delay (docs/policy.md, "The ceiling"). Never set by poised.
// Ground frame G; the tilt is the pelvis's against its standing tilt (imu_axes.hpp senses).
struct BodyTruth {
  double com_x_m = 0, com_y_m = 0;        // the centre of mass over the ground
  double com_vx_mps = 0, com_vy_mps = 0;  // its velocity
  double pitch_rad = 0, roll_rad = 0;
  std::array<double, 2> sole_x_m{}, sole_y_m{};  // the sole centres where they are
  bool step_now = false;  // step whatever the capture point says (the push has started)
};

struct CapturePoint {
  double x_m = 0, y_m = 0;    // the capture point in G
  double cx_m = 0, cy_m = 0;  // the centre of mass over the ground in G
  double beyond_m = 0;        // how far outside the support rectangle (0 inside)
};

class CaptureStep final {
 public:
  // Not RT: copies the model and reads the standing geometry from it. use_currents: the push estimate moves the
  // predicted capture point (poise); false: the IMU alone (the baseline).
  // servo_speed_radps: the swing is planned within it (the limiter enforces it anyway).
  CaptureStep(const model::RobotModel& robot, const PolicyJoints& pj, const StepSettings& s,
              double servo_speed_radps, bool use_currents);

  void reset();
  // RT-safe. While the controller stands: follows the standing tilt (the reference the capture
  // point's tilt is taken against).
  void track_standing(const Estimate& est, double dt_s);
  // RT-safe. The capture point of this estimate (kept as last_cp()); true when it lies beyond
  // what the stance holds (a step is needed). Call once a cycle, before update().
  bool check(const Estimate& est);
  // RT-safe. When idle and start: picks the leg and the landing point and begins the swing.
  // Then advances the step by dt_s and writes both legs' joints into q_d while the step owns them
  // (phase() not idle). q_d comes in with the controller's balancing command, which the stance
  // leg keeps during the swing.
  StepEvent update(const Estimate& est, bool start, double dt_s, JointVec& q_d);
  // Diagnostics (BodyTruth): from now on check() and update() take the body's state from the last
  // truth given, and touchdown takes the stepped foot where the truth has it. RT-safe (a copy).
  void set_truth(const BodyTruth& t) {
    truth_ = t;
    use_truth_ = true;
  }
  bool uses_truth() const { return use_truth_; }
  // Back to idle after kDone (the controller owns the legs again).
  void release() { phase_ = StepPhase::kIdle; }

  StepPhase phase() const { return phase_; }
  bool active() const { return phase_ != StepPhase::kIdle; }
  const CapturePoint& last_cp() const { return cp_; }
  int swing_leg() const { return swing_; }
  // The landing point (the stepping foot's sole centre in G) and the swing's planned length.
  double land_x_m() const { return land_G_.x(); }
  double land_y_m() const { return land_G_.y(); }
  double swing_s() const { return swing_T_s_; }
  double omega_radps() const { return omega_; }
  double z_com_m() const { return z_com_; }
  // The support rectangle in G (both soles at the standing pose).
  double support_x_min() const { return sup_lo_.x(); }
  double support_x_max() const { return sup_hi_.x(); }
  double support_y_min() const { return sup_lo_.y(); }
  double support_y_max() const { return sup_hi_.y(); }
  // The standing sole centres in G.
  double sole_x_m(int leg) const { return sole0_G_[leg].x(); }
  double sole_y_m(int leg) const { return sole0_G_[leg].y(); }
  // Where the step put each sole (G), valid from touchdown until done.
  double foot_x_m(int leg) const { return foot_G_[leg].x(); }
  double foot_y_m(int leg) const { return foot_G_[leg].y(); }
  int ik_failures() const { return ik_failures_; }

 private:
  using Vec3 = Eigen::Vector3d;
  void decide(const Estimate& est);
  Vec3 plan_landing(const CapturePoint& cp, double t_left_s) const;
  // Both legs' angles for the pelvis at p_GP, tilted by (pitch, roll), and the ankles at a_G[leg],
  // feet flat; false if an IK fails (q_d keeps what it had for that leg).
  bool solve_legs(const Vec3& p_GP, double pitch_rad, double roll_rad, const Vec3 a_G[2],
                  JointVec& q_d);
  bool solve_leg(int leg, const model::Pose& X_PF, JointVec& q_d);
  // solve_leg without counting a failure or touching q_d when it fails.
  bool solve_leg_quiet(int leg, const model::Pose& X_PF, JointVec& q_d);
  // The pelvis position over ankles a_G with the model's COM above target_xy (2 iterations).
  Vec3 pelvis_over(const Vec3 a_G[2], double x_m, double y_m, double z_m, JointVec& q_scratch);
  Vec3 centred_pelvis(const Vec3 a_G[2], JointVec& q_scratch);
  // The highest pelvis height at p's x, y from which both ankles are within max_reach_m.
  double reach_z(const Vec3& p, const Vec3 a_G[2]) const;

  model::RobotModel robot_;  // a copy: the controller outlives its caller's setup
  PolicyJoints pj_;
  StepSettings s_;
  bool use_currents_;
  double servo_speed_radps_;
  model::RobotData data_;
  std::vector<double> q_model_;  // model joint order, sized once
  std::array<std::array<int, model::kLegJoints>, 2> pj_index_{};  // model leg slot -> pj index
  std::array<int, kMaxJoints> model_to_pj_{};                      // model joint -> pj index

  // Standing geometry in G.
  double omega_ = 0, z_com_ = 0, mass_kg_ = 0;
  Vec3 com0_G_ = Vec3::Zero();
  Vec3 pelvis0_G_ = Vec3::Zero();            // the pelvis origin at the standing pose
  std::array<Vec3, 2> ankle0_G_{}, sole0_G_{};  // standing ankle centres and sole centres
  Vec3 sole_F_ = Vec3::Zero();               // sole centre in the foot frame
  Vec3 sup_lo_ = Vec3::Zero(), sup_hi_ = Vec3::Zero();

  static constexpr double kRefSettle_s = 1.0;
  TiltReference ref_;
  double ref_s_ = 0;  // standing time the reference has followed
  CapturePoint cp_;
  StepPhase phase_ = StepPhase::kIdle;
  int swing_ = 0, stance_ = 1;
  double t_phase_s_ = 0;   // time in the current phase
  double swing_T_s_ = 0;   // the swing's length
  Vec3 land_G_ = Vec3::Zero();       // the stepping foot's sole centre target (G)
  Vec3 swing_start_G_ = Vec3::Zero();  // its ankle at the decision
  Vec3 swing_rel_G_ = Vec3::Zero();    // the swing ankle's last reached place, from the stance ankle
  Vec3 swing_rel_est_G_ = Vec3::Zero();  // where the servos have it (swing_rel_G_ lagged)
  std::array<Vec3, 2> foot_G_{};     // soles where they stand after touchdown
  std::array<Vec3, 2> ankle_G_{};    // ankles likewise
  Vec3 p_from_G_ = Vec3::Zero(), p_to_G_ = Vec3::Zero();  // pelvis path of the current phase
  double pitch_from_ = 0, roll_from_ = 0;
  Vec3 back_from_G_ = Vec3::Zero(), back_to_G_ = Vec3::Zero();  // return swing's ankle path
  bool second_step_ = false;  // the return moves the stepped foot (it landed away)
  JointVec q_hold_{};         // the legs' last solved command
  int ik_failures_ = 0;
  BodyTruth truth_;
  bool use_truth_ = false;
  // The body's tilt against standing: the estimate's, or the truth's.
  double tilt_pitch(const Estimate& est) const;
  double tilt_roll(const Estimate& est) const;
};

}  // namespace poise::policy
