#include "policy/balance/policy_config.hpp"

#include <string_view>
#include <utility>
#include <vector>

#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::policy {

namespace {

// One YAML section: each known key read into its value (kept when absent) within its range;
// done() refuses any other key (a typo must not silently keep a default).
class Section {
 public:
  explicit Section(yaml::Fields f) : f_(std::move(f)) {}
  Section& num(const char* key, double& v, double lo, double hi) {
    keys_.push_back(key);
    v = f_.number(key, lo, hi, v);
    return *this;
  }
  Section& integer(const char* key, int& v, int lo, int hi) {
    keys_.push_back(key);
    v = f_.integer(key, lo, hi, v);
    return *this;
  }
  Section& known_also(const char* key) {
    keys_.push_back(key);
    return *this;
  }
  void done() const { f_.known(keys_); }

 private:
  yaml::Fields f_;
  std::vector<std::string_view> keys_;
};

void read_pd(const yaml::Fields& f, PdSettings& pd) {
  Section(f)
      .num("kp_pitch", pd.kp_pitch, -50, 50)
      .num("kd_pitch", pd.kd_pitch, -5, 5)
      .num("kp_roll", pd.kp_roll, -50, 50)
      .num("kd_roll", pd.kd_roll, -5, 5)
      .num("max_rad", pd.max_rad, 0, 1.5)
      .done();
}

}  // namespace

JointVec stance_command(const PolicyJoints& pj, const StanceSettings& s) {
  JointVec q = pj.standing_rad;
  for (int leg = 0; leg < 2; ++leg) {
    const double side = leg == kLegRight ? -1.0 : 1.0;
    q[pj.leg[leg][kHipRoll]] -= side * s.sway_preload_rad;
    q[pj.leg[leg][kAnkleRoll]] += side * s.sway_preload_rad;
  }
  return q;
}

PolicyConfig load_policy_config(const std::string& path) {
  const yaml::Fields root = yaml::Fields::load(path);
  if (!root.node().IsMap()) root.fail("(file)", "must be a map");
  PolicyConfig c;
  c.path = path;
  c.robot_yaml = root.file_path("robot");
  c.pose_table_yaml = root.file_path("pose_table");
  if (root.has("step_table")) c.step_table_yaml = root.file_path("step_table");
  root.opt("controller", c.controller);
  root.known({"robot", "pose_table", "step_table", "controller", "limits", "thesis", "damped",
              "feedback", "ankle", "hip", "return", "stance", "step", "safe"});

  Section(root.at("limits"))
      .num("servo_speed_radps", c.limits.servo_speed_radps, 0.01, 100)
      .num("max_dt_s", c.limits.max_dt_s, 1e-4, 1.0)
      .num("margin_rad", c.limits.margin_rad, 0, 0.5)
      .done();
  auto& t = c.thesis;
  Section(root.at("thesis"))
      .num("forward_counts", t.forward_counts, 0, 20000)
      .num("backward_counts", t.backward_counts, 0, 20000)
      .num("coronal_counts", t.coronal_counts, 0, 20000)
      .num("a", t.a, 0, 1e3)
      .num("b", t.b, 0, 1e3)
      .num("in_scale", t.in_scale, 0, 1)
      .num("out_scale", t.out_scale, 0, 1)
      .num("steady_counts", t.steady_counts, 0, 1000)
      .num("counts_to_Nm", t.counts_to_Nm, 1e-6, 1)
      .done();
  auto& d = c.damped;
  Section(root.at("damped"))
      .num("onset_Nm", d.onset_Nm, 0.01, 50)
      .num("full_Nm", d.full_Nm, 0.01, 50)
      .num("omega_in_radps", d.omega_in_radps, 0.1, 500)
      .num("omega_out_radps", d.omega_out_radps, 0.1, 500)
      .num("gyro_ff_s", d.gyro_ff_s, 0, 10)
      .num("still_radps", d.still_radps, 0, 10)
      .num("rising_Nmps", d.rising_Nmps, 0, 1000)
      .num("release_fraction", d.release_fraction, 0, 1)
      .num("again_fraction", d.again_fraction, 0, 10)
      .num("hold_min_s", d.hold_min_s, 0, 10)
      .num("hold_max_s", d.hold_max_s, 0, 60)
      .done();
  if (d.hold_max_s < d.hold_min_s) throw ConfigError(path, "damped.hold_max_s", "below hold_min_s");
  auto& f = c.feedback;
  Section(root.at("feedback"))
      .num("ankle_kp_pitch", f.ankle_kp_pitch, -10, 10)
      .num("ankle_kd_pitch", f.ankle_kd_pitch, -2, 2)
      .num("hip_kd_pitch", f.hip_kd_pitch, -2, 2)
      .num("ankle_kp_roll", f.ankle_kp_roll, -10, 10)
      .num("ankle_kd_roll", f.ankle_kd_roll, -2, 2)
      .num("hip_kd_roll", f.hip_kd_roll, -2, 2)
      .num("max_rad", f.max_rad, 0, 1.0)
      .num("tilt_ref_tau_s", f.tilt_ref_tau_s, 0.001, 100)
      .num("deadband_radps", f.deadband_radps, 0, 5)
      .num("push_ankle_kd_pitch", f.push_ankle_kd_pitch, -5, 5)
      .num("boost_s", f.boost_s, 0, 5)
      .num("low_push_window_s", f.low_push_window_s, 0.001, 0.2)
      .num("low_ankle_kd_pitch", f.low_ankle_kd_pitch, -2, 2)
      .num("low_hip_kd_pitch", f.low_hip_kd_pitch, -2, 2)
      .done();
  read_pd(root.at("ankle"), c.ankle);
  read_pd(root.at("hip"), c.hip);
  Section(root.at("return"))
      .num("approach_rad", c.ret.approach_rad, 0, 0.2)
      .num("approach_side", c.ret.approach_side, -1, 1)
      .num("settle_speed_radps", c.ret.settle_speed_radps, 0.01, 20)
      .num("at_stance_rad", c.ret.at_stance_rad, 1e-5, 0.05)
      .done();
  if (c.ret.approach_side != 1.0 && c.ret.approach_side != -1.0)
    throw ConfigError(path, "return.approach_side", "must be +1 or -1");
  if (c.ret.approach_rad > 0 && c.ret.at_stance_rad >= c.ret.approach_rad)
    throw ConfigError(path, "return.at_stance_rad", "must be below approach_rad");
  Section(root.at("stance")).num("sway_preload_rad", c.stance.sway_preload_rad, 0, 0.05).done();
  auto& st = c.step;
  {
    const yaml::Fields sf = root.at("step");
    if (sf.defined()) sf.opt("enabled", st.enabled), sf.opt("capture", st.capture);
    Section(sf)
        .num("answer_high_mps2", st.answer_high_mps2, 0, 100)
        .num("quiet_after_s", st.quiet_after_s, 0, 10.0)
        .num("answer_side_pitch_share", st.answer_side_pitch_share, 0, 10)
        .num("recoverable_m", st.recoverable_m, -0.1, 0.2)
        .num("push_horizon_s", st.push_horizon_s, 0, 0.5)
        .num("margin_m", st.margin_m, -0.05, 0.1)
        .num("max_step_m", st.max_step_m, 0, 0.3)
        .num("min_width_m", st.min_width_m, 0, 0.3)
        .num("lift_m", st.lift_m, 0, 0.1)
        .num("press_m", st.press_m, 0, 0.03)
        .num("swing_min_s", st.swing_min_s, 0.02, 2)
        .num("stance_drop_m", st.stance_drop_m, 0, 0.1)
        .num("pre_shift_m", st.pre_shift_m, 0, 0.1)
        .num("pre_shift_s", st.pre_shift_s, 0, 1)
        .num("replan_until", st.replan_until, 0, 1)
        .num("carry_until", st.carry_until, 0.2, 1)
        .num("servo_lag_s", st.servo_lag_s, 0, 0.5)
        .num("recentre_s", st.recentre_s, 0.01, 5)
        .num("still_radps", st.still_radps, 0, 10)
        .num("settle_max_s", st.settle_max_s, 0, 10)
        .num("shift_s", st.shift_s, 0.01, 5)
        .num("return_swing_s", st.return_swing_s, 0.01, 5)
        .num("second_step_m", st.second_step_m, 0, 0.2)
        .num("max_reach_m", st.max_reach_m, 0.05, 1)
        .known_also("enabled")
        .known_also("capture")
        .done();
  }
  Section(root.at("safe"))
      .integer("recover_cycles", c.safe.recover_cycles, 1, 100000)
      .num("speed_radps", c.safe.speed_radps, 0.01, 100)
      .done();
  return c;
}

}  // namespace poise::policy
