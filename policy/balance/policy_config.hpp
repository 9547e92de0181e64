#pragma once
// The controller settings (config/policy/poise.yaml; every field documented there and in
// docs/policy.md). Loaded once at start-up; the stages keep a copy.

#include <string>

#include "policy/balance/policy_joints.hpp"

namespace poise::policy {

// Limits on every command, whatever the controller asks for.
struct LimitSettings {
  double servo_speed_radps = 9.5;  // cap on every joint's speed (the URDF's limit if lower)
  double max_dt_s = 0.02;          // a longer gap between cycles moves no further than this
  double margin_rad = 0.0;         // keep this far inside the URDF limits
};

// The thesis's Mult law (docs/method.md §8.2): per cycle, rising sum: progress += in_scale *
// (a*sqrt(rise) + b*present); falling: progress -= out_scale * (a*sqrt(fall) + b*present).
struct ThesisLawSettings {
  double forward_counts = 350;    // summed sagittal counts to call it falling forwards
  double backward_counts = 1000;  // ... falling backwards (TigerBot's heavy feet)
  double coronal_counts = 350;    // the thesis gives none; the forward value
  double a = 1.0;
  double b = 0.01;
  double in_scale = 0.004;       // progress per unit Mult while the sum rises
  double out_scale = 0.001;      // ... while it falls (slower, as the thesis did)
  double steady_counts = 5;      // |Current_dif| below this is "steady"
  double counts_to_Nm = 0.0021;  // for the pose bin: 3.05 mA/count * 0.69 N·m/A
};

// poise's damped law: the target progress r from the external torque, reached through a
// critically damped second-order filter with velocity feed-forward from the gyro, held while
// the body still moves, and released slowly and without overshoot.
struct DampedLawSettings {
  double onset_Nm = 0.5;          // external torque that starts countering (either plane)
  double full_Nm = 2.0;           // torque for the full pose (progress 1)
  double omega_in_radps = 25.0;   // natural frequency going into the pose
  double omega_out_radps = 5.0;   // ... coming back to standing (slower: no momentum build-up)
  double gyro_ff_s = 0.4;         // progress rate per rad/s of fall rate (feed-forward)
  double still_radps = 0.25;      // the body is still when |pitch|,|roll| rate below this
  double rising_Nmps = 0.5;       // torque rate above which the push is still rising
  double release_fraction = 0.5;  // return once the torque fell below this share of its peak
  double again_fraction = 1.0;    // holding/returning: a new push needs this share of the peak
  double hold_min_s = 0.15;       // hold at least this long after the torque stopped rising
  double hold_max_s = 1.5;        // and at most this long
};

// poise's body feedback, added to the pose in every state but safe and the last approach to the
// stance. Per leg, in the URDF's joint senses (pitch about +y, roll about +x):
//   ankle pitch += ankle_kp_pitch*(tilt - tilt_standing) + ankle_kd_pitch*pitch_rate
//   hip pitch   += hip_kd_pitch*pitch_rate
//   ankle roll  += ankle_kp_roll*(roll tilt about +x) + ankle_kd_roll*roll_rate,  hip roll likewise
// each clamped to +-max_rad. A positive gain is stabilising: with the feet flat, adding d to an
// ankle or hip pitch joint turns the body above it by -d about +y, against a tilt or rate of +d.
// The rate terms damp the sway that carries a holding robot past upright after a push; rates are
// taken beyond a deadband (the gyro's noise), so a robot standing still gets no offset at all and
// stands in exactly the standing pose.
struct FeedbackSettings {
  double ankle_kp_pitch = 0.0, ankle_kd_pitch = 0.2, hip_kd_pitch = 0.1;
  double ankle_kp_roll = 0.0, ankle_kd_roll = 0.0, hip_kd_roll = 0.0;
  double max_rad = 0.35;
  double tilt_ref_tau_s = 0.5;   // the standing tilt: low-passed while standing
  double deadband_radps = 0.05;  // rates within this are 0 (standing still: the exact stance)
  // For boost_s after the push is detected (from the currents), the ankle pitch damping is
  // raised by push_ankle_kd_pitch: stiff damping while the push lasts, which as a standing gain
  // would make the loop oscillate (servo and gyro lag).
  double push_ankle_kd_pitch = 0.4;
  double boost_s = 0.2;
  // A push low on the body (push_height.hpp), judged over low_push_window_s from its detection,
  // is damped with the low_* pitch gains instead, with no boost: the torso's rate is not the
  // body's fall there, and damping it at the ankles tipped the robot (docs/policy.md).
  double low_push_window_s = 0.01;
  double low_ankle_kd_pitch = 0.0, low_hip_kd_pitch = 0.1;
};

// The IMU-driven baselines: joint offset = kp*(tilt - tilt_standing) + kd*rate per axis (pitch
// about +y, roll about +x; the same stabilising sense as FeedbackSettings), saturated at max_rad.
struct PdSettings {
  double kp_pitch = 1.0, kd_pitch = 0.05;
  double kp_roll = 1.0, kd_roll = 0.05;
  double max_rad = 0.35;
};

// Coming back to standing the same way every time despite backlash: each joint makes its last
// approach to the stance from the side approach_side (+1/-1), from approach_rad away, slowly.
struct ReturnSettings {
  double approach_rad = 0.02;
  double approach_side = 1.0;
  double settle_speed_radps = 0.5;
  double at_stance_rad = 0.002;  // within this of the target counts as arrived
};

// The standing command's hold on the sideways sway. With both feet down, the pelvis and the two
// legs form a four-bar linkage whose one freedom (the pelvis moving sideways over level soles,
// the legs leaning alike) gravity makes unstable; within the roll servos' deadband nothing holds
// it, so a robot commanded to stand upright leans until the servos catch it at one edge of their
// bands, and a push from that side meets them at once while one from the other side first crosses
// the whole band (docs/policy.md, "The sway preload"). sway_preload_rad commands each leg's hip
// and ankle roll a sway of the pelvis towards that leg's own side (soles still flat): beyond the
// deadband, the legs hold the sway against each other, the stance stays centred and a push from
// either side meets the same servos. 0: the stance as described.
struct StanceSettings {
  double sway_preload_rad = 0.0;
};

// The capture step (capture_step.hpp): when to step, where, and how fast. Lengths in the ground
// frame (x forward, y left), times in seconds.
struct StepSettings {
  bool enabled = false;          // poise steps (the IMU-only stepping baseline always does)
  // With step.enabled: the closed-form capture step (capture_step.hpp) for the falls the step
  // table (step_table.hpp, config `step_table`) has no answer for; false: only the answers.
  bool capture = true;
  // A step-table answer is played only for a push whose torso's forward specific force change,
  // towards the fall, is at least this at the pitch rate's crossing: a chest push moves the torso
  // with it (4.7-13 m/s^2 for 8-26 N·m at R1), a shove low on the legs hardly at all (at most
  // 1.1 m/s^2 for hard ones, 8-14 N·m at R4-R8), though it tips the torso as fast. Unit: [m/s^2]
  double answer_high_mps2 = 3.0;
  // After a step (an answer or a capture step), standing again: the currents' pushes count again
  // once the estimator has learned its standing baseline in the new stance (Estimate::
  // baseline_learnings grew; before that a push is the old stance's baseline), at the latest this
  // long after. Unit: [s]
  double quiet_after_s = 3.0;
  // A side answer is played only for a push whose pitch rate is at most this share of its roll
  // rate at the roll rate's crossing: a push at the side turns the torso sideways only (at most
  // 0.25 at R9 and R10, 15-28 N·m, seed 1), a hard shove on one leg from the front or behind
  // rolls it as fast and pitches it as fast too (0.5-1.8 at R4-R8, 8-14 N·m, seed 5).
  double answer_side_pitch_share = 0.4;
  double recoverable_m = 0.0;    // a capture point this far outside the soles is still held
  double push_horizon_s = 0.05;  // currents: the measured push torque is assumed to last this long
  double margin_m = 0.02;        // the stepping sole's centre lands this far beyond the capture point
  double max_step_m = 0.12;      // landing within this of the foot's standing place
  double min_width_m = 0.08;     // sole centres at least this far apart sideways (no crossing)
  double lift_m = 0.025;         // swing height of the sole
  double press_m = 0.005;        // the placed foot is commanded this far below the floor
  double swing_min_s = 0.12;     // the swing lasts at least this long
  double stance_drop_m = 0.0;    // the stance leg bends this much in the swing (reach)
  // Before the lift, both feet still down, the pelvis moves this far sideways towards the stance
  // foot over pre_shift_s: the weight goes over the stance sole first (0: lift at once).
  double pre_shift_m = 0.0;
  double pre_shift_s = 0.0;
  double replan_until = 0.7;     // share of the swing during which the landing point follows ξ
  double carry_until = 0.6;      // share of the swing by which the foot is over the landing point
  double servo_lag_s = 0.04;     // the foot follows its command with this first-order lag
  double recentre_s = 0.3;       // after touchdown: pelvis level and over the middle of the feet
  double still_radps = 0.3;      // landed: the body is still below this rate
  double settle_max_s = 0.8;     // ... or this long after touchdown
  double shift_s = 0.45;         // return: pelvis over the stance foot, and back
  double return_swing_s = 0.35;  // return: the stepped foot back beside the stance foot
  double second_step_m = 0.01;   // the return steps only if the foot landed this far away
  double max_reach_m = 0.295;    // hip centre to ankle centre at most (thigh + shin 0.30)
};

struct SafeSettings {
  int recover_cycles = 20;   // consecutive valid estimates before leaving safe
  double speed_radps = 2.0;  // the safe stance is approached at this speed
};

struct PolicyConfig {
  std::string path;                  // the YAML it came from (for messages)
  std::string robot_yaml;            // resolved path of the robot description
  std::string pose_table_yaml;       // resolved path of the pose table
  std::string step_table_yaml;       // resolved path of the step table, "" when not given
  std::string controller = "poise";  // the default for programs that take one
  LimitSettings limits;
  ThesisLawSettings thesis;
  DampedLawSettings damped;
  FeedbackSettings feedback;
  PdSettings ankle{1.0, 0.05, 1.0, 0.05, 0.35};
  PdSettings hip{1.5, 0.08, 1.0, 0.05, 0.5};
  ReturnSettings ret;
  StanceSettings stance;
  StepSettings step;
  SafeSettings safe;
};

// poise's standing command: the robot's standing pose with the sway preload (StanceSettings):
// the left leg's hip roll turns the leg about +x by -p and its ankle roll by +p (the pelvis to the
// left over the level sole), the right leg's the mirror. Not RT (at construction).
JointVec stance_command(const PolicyJoints& pj, const StanceSettings& s);

// Reads config/policy/poise.yaml (absent fields keep the defaults above; unknown fields and
// out-of-range values throw ConfigError with file, field and reason). Not RT.
PolicyConfig load_policy_config(const std::string& path);

}  // namespace poise::policy
