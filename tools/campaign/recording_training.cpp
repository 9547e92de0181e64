#include "tools/campaign/recording_training.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "estimators/push/imu_only_detector.hpp"
#include "estimators/push/push_estimator.hpp"
#include "rt/config_error.hpp"

namespace poise::campaign {

RecordingTrials trials_from_recording(const ReplaySetup& setup, const rt::Recording& rec,
                                      const std::string& name, const std::vector<PushLabel>& all) {
  RecordingTrials out;
  // This recording's labels, each with its time after the first cycle.
  const std::vector<PushLabel> own = labels::labels_of_recording(
      all, name, rec.cycles.empty() ? 0.0 : static_cast<double>(rec.cycles.front().t_ns) * 1e-9,
      rec.cycles.empty() ? 0.0 : static_cast<double>(rec.cycles.back().t_ns) * 1e-9);
  std::vector<const PushLabel*> labels;
  for (const PushLabel& l : own) labels.push_back(&l);
  out.labels.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) out.labels[i].t_label_s = labels[i]->t_s;
  std::vector<TrialResult> pushed(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    TrialSpec& s = pushed[i].spec;
    s.index = static_cast<int>(i);
    s.region = labels[i]->region;
    s.from_deg = labels[i]->from_deg;
    s.magnitude_Nm = labels[i]->magnitude_Nm;
    s.t_push_s = labels[i]->t_s;
    s.controller = "recording";
    pushed[i].true_Nm = labels[i]->magnitude_Nm;
  }
  TrialResult quiet;
  quiet.spec.quiet = true;
  quiet.spec.controller = "recording";
  if (rec.cycles.empty()) return out;

  // The pipeline's input stage and the estimators, as poised ran them (rt/pipeline/pipeline.cpp):
  // the sensor checks first, then each estimator with the command the previous cycle sent.
  rt::SensorHealth health;
  health.init(setup.health, setup.channels);
  est::PushEstimator estimator;
  estimator.init(setup.est, setup.model);
  est::ImuOnlyDetector imu_detector;
  imu_detector.init(setup.est, est::imu_torque_model(*setup.model));
  JointCommand last_cmd;
  last_cmd.n_joints = static_cast<uint16_t>(setup.model->nq());
  for (int j = 0; j < setup.model->nq(); ++j) last_cmd.q_rad[static_cast<std::size_t>(j)] = setup.model->standing()[static_cast<std::size_t>(j)];
  SensorFrame checked;
  Estimate e_cur, e_imu;
  const int64_t t0 = rec.cycles.front().t_ns;
  int current = -1;           // the label whose onset was matched, awaiting its classification
  const double learn_s = setup.est.baseline.learn_s;
  for (const rt::CycleRecord& c : rec.cycles) {
    const int64_t t = c.t_ns;
    const double t_s = static_cast<double>(t - t0) * 1e-9;
    health.step(c.in, std::span<const double>(e_cur.tau_gravity_Nm.data(), e_cur.n_joints), t,
                checked);
    estimator.step(checked, last_cmd, t, e_cur);
    imu_detector.step(checked, last_cmd, t, e_imu);
    last_cmd = c.cmd;

    // Which label's window this cycle is in (before it: -1).
    int near = -1;
    bool quiet_now = t_s >= learn_s;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const double dt = t_s - labels[i]->t_s;
      if (dt >= -setup.label_before_s && dt <= setup.detect_window_s) near = static_cast<int>(i);
      // Quiet standing is what the campaign calls it: before the push starts, and long after.
      if (dt >= 0 && dt <= setup.after_push_s) quiet_now = false;
    }
    if (e_cur.push_onset) {
      if (near >= 0 && !out.labels[static_cast<std::size_t>(near)].detected) {
        RecordingMatch& m = out.labels[static_cast<std::size_t>(near)];
        m.detected = true;
        m.latency_ms = (t_s - labels[static_cast<std::size_t>(near)]->t_s) * 1e3;
        pushed[static_cast<std::size_t>(near)].current.detected = true;
        pushed[static_cast<std::size_t>(near)].current.latency_ms = m.latency_ms;
        current = near;
      } else if (t_s >= learn_s && near < 0) {
        out.unlabelled_onsets_s.push_back(t_s);
      }
    }
    if (current >= 0 && estimator.classified()) {
      TrialResult& r = pushed[static_cast<std::size_t>(current)];
      r.classified = true;
      r.rule_region = static_cast<int>(estimator.rule_region());
      r.lda_region = static_cast<int>(estimator.lda_region());
      r.reported_region = static_cast<int>(e_cur.region);
      r.est_Nm = e_cur.push_Nm;
      r.saturated = estimator.features().saturated;
      const est::PushFeatures& f = estimator.features();
      r.features.assign(static_cast<std::size_t>(est::PushFeatures::size(f.n_channels)), 0.0);
      f.to_vector(r.features);
      f.magnitude_inputs(setup.est.waist_channel, r.magnitude_inputs);
      current = -1;
    }
    if (quiet_now) {
      quiet.quiet_peak_imu = std::max(quiet.quiet_peak_imu, imu_detector.ratio());
      quiet.quiet_peak_current_Nm = std::max(quiet.quiet_peak_current_Nm, estimator.detection_Nm());
      quiet.quiet_peak_current_roll_Nm =
          std::max(quiet.quiet_peak_current_roll_Nm, estimator.detection_roll_Nm());
      quiet.quiet_s += 1.0 / rec.header.rate_hz;
    }
  }
  out.results = std::move(pushed);
  out.results.push_back(quiet);
  return out;
}

}  // namespace poise::campaign
