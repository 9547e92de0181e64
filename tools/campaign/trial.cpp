#include "tools/campaign/trial.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "drivers/sim/base_swing.hpp"
#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_robot.hpp"
#include "estimators/push/imu_only_detector.hpp"
#include "estimators/push/push_estimator.hpp"
#include "policy/balance/imu_pd_controller.hpp"
#include "policy/balance/pose_controller.hpp"
#include "rt/pipeline/output_limiter.hpp"
#include "rt/poised/pipeline_setup.hpp"
#include "tools/campaign/controllers.hpp"

namespace poise::campaign {

namespace {

bool before_push_now(int64_t t, int64_t push_ns, bool quiet) { return quiet || t < push_ns; }

// Which feet touch the floor (bit 0 left, bit 1 right), from the simulator's contacts.
unsigned feet_on_floor(const mjModel* m, const mjData* d, const int foot_body[2]) {
  unsigned on = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = m->geom_bodyid[d->contact[i].geom1], b2 = m->geom_bodyid[d->contact[i].geom2];
    for (int leg = 0; leg < 2; ++leg) {
      const bool foot = b1 == foot_body[leg] || b2 == foot_body[leg];
      const bool floor = b1 == 0 || b2 == 0;  // the world body holds the floor
      if (foot && floor) on |= 1u << leg;
    }
  }
  return on;
}

}  // namespace

TrialResult run_trial(const TrialContext& ctx, const TrialSpec& spec, const TrialHook& hook) {
  TrialResult res;
  res.spec = spec;

  sim::SimConfig simcfg = ctx.sim;
  simcfg.seed = spec.seed;
  simcfg.mode = sim::SimMode::kLockstep;
  sim::SimRobot robot(simcfg);
  if (!spec.quiet) {
    char text[192];
    std::snprintf(text, sizeof text, "R%d:%.4fNm@%.4f,from=%.2f,dur=%.4f,off=%.4f/%.4f/%.4f",
                  spec.region, spec.magnitude_Nm, spec.t_push_s,
                  std::fmod(spec.from_deg + 720.0, 360.0), spec.duration_s, spec.offset_m[0],
                  spec.offset_m[1], spec.offset_m[2]);
    robot.schedule_push(sim::parse_push_spec(text));
  }

  // The estimator uses the trial's controller's magnitude regression (TrainedParams::magnitude_for).
  // An entry with @imu: the same controller, driven by the IMU-only estimate.
  const ControllerEntry entry = parse_controller_entry(spec.controller);
  est::EstimatorConfig ecfg = ctx.est;
  ecfg.controller = entry.controller;
  est::PushEstimator estimator;
  estimator.init(ecfg, ctx.model);
  est::ImuOnlyDetector imu_detector;
  imu_detector.init(ctx.est, est::imu_torque_model(*ctx.model));
  rt::SensorHealth health;
  health.init(ctx.health, ctx.health_channels);
  SensorFrame checked;
  ControllerContext cc{ctx.est.robot_yaml, ctx.model->standing(), ctx.campaign.policy_yaml};
  std::unique_ptr<PolicyStage> controller = make_controller(spec.controller, cc);
  // Every command through the limiter poised's pipeline ends with, at the same limits, so a
  // trial moves the joints as poised would.
  rt::OutputLimiter limiter;
  limiter.init(joint_limits(*ctx.model), ctx.est.robot_yaml);

  const auto period_ns = static_cast<int64_t>(std::llround(1e9 / ctx.campaign.rate_hz));
  const auto n_cycles = static_cast<int64_t>(std::llround(spec.length_s * ctx.campaign.rate_hz));
  const auto push_ns = static_cast<int64_t>(std::llround(spec.t_push_s * 1e9));
  const double learn_s = ctx.est.baseline.learn_s;
  const double detect_window_s = 0.5;  // an onset this long after the push start is its detection

  SensorFrame frame;
  JointCommand cmd;
  cmd.n_joints = static_cast<uint16_t>(ctx.model->nq());
  for (int j = 0; j < cmd.n_joints; ++j) cmd.q_rad[j] = ctx.model->standing()[j];
  Estimate e_cur, e_imu;
  PolicyOutput pout;
  const int nch = ctx.est.current.n_channels;
  std::vector<double> base_counts(nch, 0.0);
  bool base_taken = false;
  int base_n = 0;
  double sag_prev = 0, cor_prev = 0;
  bool extra_pending = false;  // an extra onset not classified yet
  std::vector<double> i_ref_A(static_cast<std::size_t>(nch), 0.0);
  const auto& cal = ctx.est.current.cal;  // each channel's counts and amps
  const mjModel* mm = robot.model();
  const int foot_body[2] = {mj_name2id(mm, mjOBJ_BODY, ctx.model->legs[0].foot_link.c_str()),
                            mj_name2id(mm, mjOBJ_BODY, ctx.model->legs[1].foot_link.c_str())};
  auto feet_apart = [&] {
    const double* a = robot.data()->xpos + 3 * foot_body[0];
    const double* b = robot.data()->xpos + 3 * foot_body[1];
    return std::hypot(a[0] - b[0], a[1] - b[1]);
  };
  double apart0 = 0;
  // The step trace (recorded trials): the controller's capture step, if it has one, and the
  // ground frame of the standing robot (midway between the soles before the push).
  const policy::CaptureStep* cstep = nullptr;
  if (const auto* pc = dynamic_cast<const policy::PoseController*>(controller.get()))
    cstep = pc->capture_step();
  else if (const auto* ic = dynamic_cast<const policy::ImuPdController*>(controller.get()))
    cstep = ic->capture_step();
  auto sole_W = [&](int leg, double out[3]) {
    const double* p = robot.data()->xpos + 3 * foot_body[leg];
    const double* R = robot.data()->xmat + 9 * foot_body[leg];
    const Eigen::Vector3d& s = ctx.model->legs[leg].p_F_sole;
    for (int i = 0; i < 3; ++i) out[i] = p[i] + R[3 * i] * s.x() + R[3 * i + 1] * s.y() + R[3 * i + 2] * s.z();
  };
  // --step-oracle: the controller's capture step is given the simulator's truth each cycle.
  policy::CaptureStep* oracle_step = nullptr;
  if (ctx.campaign.step_oracle) {
    if (auto* pc = dynamic_cast<policy::PoseController*>(controller.get()))
      oracle_step = pc->capture_step();
    else if (auto* ic = dynamic_cast<policy::ImuPdController*>(controller.get()))
      oracle_step = ic->capture_step();
  }
  double o_g0[3] = {0, 0, 0}, o_com_prev[2] = {0, 0}, o_pitch0 = 0, o_roll0 = 0;
  bool o_seen = false;
  double g0[3] = {0, 0, 0}, com_prev[3] = {0, 0, 0}, com_v[2] = {0, 0}, omega_true = 0;
  bool com_seen = false;
  bool lifted = false;       // the stepping foot left the floor since
  int64_t standing_from_ns = 0, last_ns = 0;  // the controller's latest entry into standing
  sim::BaseSwing swing;  // the base's tilt against its pre-push tilt, in its own frame

  for (int64_t k = 0; k < n_cycles; ++k) {
    const int64_t t = k * period_ns;
    robot.read(t, frame);
    if (robot.fault().active) {
      res.sim_fault = true;
      res.fault_where = robot.fault().where.data();
      break;
    }
    if (hook) hook(static_cast<double>(t) * 1e-9, robot);
    swing.add(robot.data()->qpos + 3, t < push_ns || spec.quiet);  // the free root's quaternion
    if (oracle_step) {
      // The truth in the step's ground frame: origin midway between the soles before the push,
      // the world's axes; the pelvis's tilt against its tilt before the push; the centre of
      // mass's velocity differenced over one cycle (no filter: no delay beyond half a cycle).
      double sl[3], sr[3];
      sole_W(0, sl), sole_W(1, sr);
      const double* com = robot.data()->subtree_com;
      const double* qr = robot.data()->qpos + 3;
      const double zx = 2 * (qr[1] * qr[3] + qr[0] * qr[2]),
                   zy = 2 * (qr[2] * qr[3] - qr[0] * qr[1]),
                   zz = 1 - 2 * (qr[1] * qr[1] + qr[2] * qr[2]);
      const double pitch = std::atan2(zx, zz), roll = -std::asin(std::clamp(zy, -1.0, 1.0));
      if (t < push_ns || spec.quiet) {
        for (int i = 0; i < 3; ++i) o_g0[i] = 0.5 * (sl[i] + sr[i]);
        o_pitch0 = pitch, o_roll0 = roll;
      }
      policy::BodyTruth b;
      b.com_x_m = com[0] - o_g0[0];
      b.com_y_m = com[1] - o_g0[1];
      const double dt = 1.0 / ctx.campaign.rate_hz;
      if (o_seen) {
        b.com_vx_mps = (com[0] - o_com_prev[0]) / dt;
        b.com_vy_mps = (com[1] - o_com_prev[1]) / dt;
      }
      o_seen = true;
      o_com_prev[0] = com[0], o_com_prev[1] = com[1];
      b.pitch_rad = pitch - o_pitch0;
      b.roll_rad = roll - o_roll0;
      const double* s2[2] = {sl, sr};
      for (int leg = 0; leg < 2; ++leg) {
        b.sole_x_m[leg] = s2[leg][0] - o_g0[0];
        b.sole_y_m[leg] = s2[leg][1] - o_g0[1];
      }
      b.step_now = ctx.campaign.step_oracle_onset && !spec.quiet && t >= push_ns;
      oracle_step->set_truth(b);
    }
    {
      // As in poised's pipeline: before the estimator, with the model's torque of its estimate of
      // the cycle before. The estimator sees the frame as it came: the campaign's figures do not
      // depend on this.
      const uint32_t bits = health.step(
          frame, std::span<const double>(e_cur.tau_gravity_Nm.data(), e_cur.n_joints), t, checked);
      if (static_cast<double>(t) * 1e-9 >= learn_s) {
        res.health_verdict_cycles += bits != 0;
        res.health_bits |= bits;
        res.health_current_noise_peak = std::max(res.health_current_noise_peak, health.current_noise());
        res.health_current_sigma_peak =
            std::max(res.health_current_sigma_peak, health.current_noise_sigma());
        res.health_imu_noise_peak = std::max(res.health_imu_noise_peak, health.imu_noise());
        res.health_limp_spell_peak_s = std::max(res.health_limp_spell_peak_s, health.limp_spell_s());
      }
    }
    const uint32_t learnings = e_cur.baseline_learnings;
    estimator.step(frame, cmd, t, e_cur);
    if (e_cur.baseline_learnings > learnings && learnings > 0 && t >= push_ns &&
        res.baseline_relearn_ms < 0)
      res.baseline_relearn_ms = static_cast<double>(t - push_ns) * 1e-6;
    imu_detector.step(frame, cmd, t, e_imu);
    controller->step(entry.imu_estimate ? e_imu : e_cur, frame, t, pout);
    if (t < push_ns || spec.quiet) apart0 = feet_apart();
    if (pout.transition && pout.state == BalanceState::kStanding) standing_from_ns = t;
    last_ns = t;
    if (pout.transition && !before_push_now(t, push_ns, spec.quiet)) {
      const double ms = static_cast<double>(t - push_ns) * 1e-6;
      if (pout.state == BalanceState::kCountering && res.counter_ms < 0) res.counter_ms = ms;
      if (pout.state == BalanceState::kStepping) {
        if (++res.steps == 1) res.step_decision_ms = ms;
      } else if (pout.state == BalanceState::kLanding && res.step_placed_ms < 0) {
        res.step_placed_ms = ms;
      }
    }
    if (res.steps > 0 && res.step_touchdown_ms < 0) {
      // Touchdown: both feet on the floor again after one of them left it.
      const unsigned on = feet_on_floor(mm, robot.data(), foot_body);
      if (on != 3u) lifted = true;
      if (lifted && on == 3u) res.step_touchdown_ms = static_cast<double>(t - push_ns) * 1e-6;
    }
    cmd.t_ns = t;
    limiter.apply(pout.q_target_rad, 1.0 / ctx.campaign.rate_hz, cmd);
    robot.write(t, cmd);

    const double t_s = static_cast<double>(t) * 1e-9;
    // The physical bound on any current-based detector: the first cycle at which a sensed
    // servo's true supply current (the sim's, before shunt, filter, noise and ADC) has moved
    // by one ADC count from its value when the push started.
    if (!spec.quiet) {
      if (t < push_ns) {
        for (int c = 0; c < nch; ++c) i_ref_A[c] = robot.joint_supply_A(ctx.est.channel_joint[c]);
      } else if (res.supply_bound_ms < 0) {
        for (int c = 0; c < nch; ++c)
          if (std::abs(robot.joint_supply_A(ctx.est.channel_joint[c]) - i_ref_A[c]) >
              cal[c].amps_per_count())
            res.supply_bound_ms = static_cast<double>(t - push_ns) * 1e-6;
      }
    }
    const bool before_push = spec.quiet || t < push_ns;
    const bool learning = t_s < learn_s;
    // Current-based detector.
    if (e_cur.push_onset) {
      if (before_push) {
        if (!learning) ++res.current.false_alarms;
      } else if (!res.current.detected && t_s - spec.t_push_s <= detect_window_s) {
        res.current.detected = true;
        res.current.latency_ms = static_cast<double>(t - push_ns) * 1e-6;
      } else if (res.current.detected) {
        ++res.extra_onsets;
        extra_pending = true;
      }
    }
    if (extra_pending && estimator.classified() && !e_cur.push_onset) {
      extra_pending = false;
      const bool kept = (e_cur.flags & (kEstWithdrawn | kEstFootSlip)) == 0;
      if (kept) ++res.extra_events;
      res.extras.push_back({static_cast<double>(t - push_ns) * 1e-6, e_cur.push_Nm, kept});
    }
    if (estimator.classified() && res.current.detected && !res.classified) {
      res.classified = true;
      res.rule_region = static_cast<int>(estimator.rule_region());
      res.lda_region = static_cast<int>(estimator.lda_region());
      res.reported_region = static_cast<int>(e_cur.region);
      res.est_Nm = e_cur.push_Nm;
      res.est_class = static_cast<int>(e_cur.magnitude);
      res.saturated = estimator.features().saturated;
      res.slip = (e_cur.flags & kEstFootSlip) != 0;
      res.ankle_sum_peak_Nm = estimator.ankle_sum_peak_Nm();
      res.window_gyro_peak_radps = estimator.window_gyro_peak_radps();
      res.current.sagittal_dir = e_cur.sagittal_dir;
      res.current.coronal_dir = e_cur.coronal_dir;
      const est::PushFeatures& f = estimator.features();
      res.features.assign(static_cast<std::size_t>(est::PushFeatures::size(f.n_channels)), 0.0);
      f.to_vector(res.features);
      f.magnitude_inputs(ctx.est.waist_channel, res.magnitude_inputs);
    }
    // IMU-only detector.
    if (e_imu.push_onset) {
      if (before_push) {
        if (!learning) ++res.imu.false_alarms;
      } else if (!res.imu.detected && t_s - spec.t_push_s <= detect_window_s) {
        res.imu.detected = true;
        res.imu.latency_ms = static_cast<double>(t - push_ns) * 1e-6;
        res.imu.sagittal_dir = e_imu.sagittal_dir;
        res.imu.coronal_dir = e_imu.coronal_dir;
      }
    }
    if (imu_detector.classified() && res.imu.detected && res.imu_est_class == 0) {
      res.imu_est_Nm = e_imu.push_Nm;
      res.imu_est_class = static_cast<int>(e_imu.magnitude);
      res.imu_region = static_cast<int>(e_imu.region);
    }
    if (before_push && !learning) {
      res.quiet_peak_imu =
          imu_detector.ratio() > res.quiet_peak_imu ? imu_detector.ratio() : res.quiet_peak_imu;
      if (estimator.detection_Nm() > res.quiet_peak_current_Nm)
        res.quiet_peak_current_Nm = estimator.detection_Nm();
      res.quiet_peak_current_roll_Nm =
          std::max(res.quiet_peak_current_roll_Nm, estimator.detection_roll_Nm());
      res.quiet_peak_direction_Nm.resize(static_cast<std::size_t>(ctx.est.n_onset_directions), 0.0);
      for (int d = 0; d < ctx.est.n_onset_directions; ++d)
        res.quiet_peak_direction_Nm[static_cast<std::size_t>(d)] =
            std::max(res.quiet_peak_direction_Nm[static_cast<std::size_t>(d)],
                     estimator.onset_direction_Nm(d));
    }
    if (!before_push && res.onset_change.empty() &&
        ctx.est.onset_detector == est::OnsetDetector::kRampFit &&
        (estimator.detection_Nm() > ctx.est.onset_Nm ||
         estimator.detection_roll_Nm() > ctx.est.onset_roll_Nm)) {
      const auto& ch = estimator.ramp_change_Nm();
      double norm2 = 0;
      for (int c = 0; c < nch; ++c) norm2 += ch[c] * ch[c];
      res.onset_change.assign(static_cast<std::size_t>(nch), 0.0);
      for (int c = 0; c < nch; ++c)
        res.onset_change[static_cast<std::size_t>(c)] = norm2 > 0 ? ch[c] / std::sqrt(norm2) : 0.0;
    }

    if (spec.record) {
      // The standing counts: their mean over the estimator's learning window.
      if (!base_taken && t_s < learn_s) {
        for (int c = 0; c < nch; ++c) base_counts[c] += frame.current.counts[c];
        ++base_n;
      } else if (!base_taken) {
        for (int c = 0; c < nch; ++c) base_counts[c] /= std::max(1, base_n);
        base_taken = true;
      }
      if (base_taken) {
        SeriesPoint p;
        p.t_s = t_s;
        p.counts_over.resize(nch);
        for (int c = 0; c < nch; ++c) p.counts_over[c] = frame.current.counts[c] - base_counts[c];
        p.supply_counts.resize(nch);
        for (int c = 0; c < nch; ++c)
          p.supply_counts[c] = robot.joint_supply_A(ctx.est.channel_joint[c]) / cal[c].amps_per_count();
        p.sagittal_counts = e_cur.sagittal_counts;
        p.coronal_counts = e_cur.coronal_counts;
        p.sagittal_dif = e_cur.sagittal_counts - sag_prev;
        p.coronal_dif = e_cur.coronal_counts - cor_prev;
        p.sagittal_Nm = e_cur.sagittal_Nm;
        p.coronal_Nm = e_cur.coronal_Nm;
        p.pitch_rate = e_cur.pitch_rate_radps;
        p.roll_rate = e_cur.roll_rate_radps;
        p.detection_Nm = estimator.detection_Nm();
        p.imu_ratio = imu_detector.ratio();
        p.imu_sagittal_Nm = e_imu.sagittal_Nm;
        p.imu_coronal_Nm = e_imu.coronal_Nm;
        p.state = static_cast<int>(pout.state);
        if (cstep) p.cp_x = cstep->last_cp().x_m, p.cp_y = cstep->last_cp().y_m;
        const double* com = robot.data()->subtree_com;  // the world body's subtree: the robot
        double sl[3], sr[3];
        sole_W(0, sl), sole_W(1, sr);
        if (t < push_ns) {
          for (int i = 0; i < 3; ++i) g0[i] = 0.5 * (sl[i] + sr[i]);
          omega_true = std::sqrt(9.81 / std::max(0.05, com[2] - g0[2]));
        }
        const double dt = 1.0 / ctx.campaign.rate_hz;
        if (com_seen) {
          // The COM's velocity, differenced and lightly smoothed (5 ms).
          const double a = dt / (dt + 0.005);
          for (int i = 0; i < 2; ++i) com_v[i] += a * ((com[i] - com_prev[i]) / dt - com_v[i]);
        }
        com_seen = true;
        for (int i = 0; i < 3; ++i) com_prev[i] = com[i];
        p.com_x = com[0] - g0[0], p.com_y = com[1] - g0[1];
        p.true_cp_x = p.com_x + com_v[0] / omega_true;
        p.true_cp_y = p.com_y + com_v[1] / omega_true;
        const double* s2[2] = {sl, sr};
        for (int leg = 0; leg < 2; ++leg) {
          p.foot_x[leg] = s2[leg][0] - g0[0];
          p.foot_y[leg] = s2[leg][1] - g0[1];
          p.foot_z[leg] = s2[leg][2] - g0[2];
        }
        p.feet_on = feet_on_floor(mm, robot.data(), foot_body);
        res.series.push_back(std::move(p));
      }
    }
    sag_prev = e_cur.sagittal_counts;
    cor_prev = e_cur.coronal_counts;
  }
  res.fallen = robot.ground_truth().fallen;
  res.feet_down_at_end = feet_on_floor(mm, robot.data(), foot_body) == 3u;
  res.feet_apart_error_m = std::abs(feet_apart() - apart0);
  res.stance_at_end = res.feet_down_at_end && res.feet_apart_error_m < 0.01;
  constexpr double kDeg = 180.0 / 3.141592653589793;
  res.first_swing_deg = swing.peak_rad() * kDeg;
  res.second_swing_deg = swing.opposite_rad() * kDeg;
  res.end_tilt_deg = swing.tilt_rad() * kDeg;
  res.end_turn_deg = swing.turn_rad() * kDeg;
  res.second_swing =
      res.second_swing_deg > std::max(ctx.campaign.sweep_swing_deg, 0.2 * res.first_swing_deg);
  res.final_state = static_cast<int>(pout.state);
  res.standing_s = pout.state == BalanceState::kStanding
                       ? static_cast<double>(last_ns - standing_from_ns) * 1e-9
                       : 0.0;
  res.returned_to_standing = !res.fallen && !res.sim_fault &&
                             pout.state == BalanceState::kStanding && res.end_tilt_deg < 1.0 &&
                             !res.second_swing && res.stance_at_end;
  res.max_tilt_deg = robot.ground_truth().max_tilt_deg;
  res.baseline_relearned = estimator.baseline_relearned();
  res.baseline_relearn_refused = estimator.baseline_relearn_refused();
  res.baseline_relearn_shift_Nm = estimator.baseline_relearn_shift_Nm();
  if (res.fallen && !spec.quiet && robot.ground_truth().fallen_t_s >= 0)
    res.fall_ms = (robot.ground_truth().fallen_t_s - spec.t_push_s) * 1e3;
  if (!robot.push_log().empty() && robot.push_log().front().applied)
    res.true_Nm = robot.push_log().front().magnitude_Nm;
  res.quiet_s = std::max(0.0, (spec.quiet ? spec.length_s : spec.t_push_s) - learn_s);
  return res;
}

}  // namespace poise::campaign
