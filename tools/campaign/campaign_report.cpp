#include "tools/campaign/campaign_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "estimators/push/estimate_names.hpp"
#include "rt/pipeline/safety_supervisor.hpp"

namespace poise::campaign {
namespace {

using nlohmann::json;

const char* region_name(int r) {
  return to_string(r >= 1 && r <= 10 ? static_cast<PushRegion>(r) : PushRegion::kNone);
}

// The direction the robot falls for a push from from_deg: from the front (0°) it falls
// backwards (sagittal −1); from the left (90°) it falls to its right (coronal −1).
int8_t expected_sagittal(double from_deg) {
  const double c = std::cos(from_deg * M_PI / 180.0);
  return c > 0.5 ? -1 : (c < -0.5 ? 1 : 0);
}
int8_t expected_coronal(double from_deg) {
  const double s = std::sin(from_deg * M_PI / 180.0);
  return s > 0.5 ? -1 : (s < -0.5 ? 1 : 0);
}

json confusion(const std::vector<const TrialResult*>& rs, int TrialResult::*pred,
               const std::vector<int>& regions) {
  // rows: true region; columns: predicted R1..R10 then none.
  json m = json::object();
  int right = 0, n = 0, right_no23 = 0, n_no23 = 0;
  for (int t : regions) {
    std::vector<int> row(11, 0);
    for (const TrialResult* r : rs) {
      if (r->spec.region != t) continue;
      const int p = r->*pred;
      row[p >= 1 && p <= 10 ? p - 1 : 10]++;
      ++n;
      right += p == t;
      if (t != 2 && t != 3) {
        ++n_no23;
        right_no23 += p == t;
      }
    }
    m[region_name(t)] = row;
  }
  json out;
  out["columns"] = {"R1", "R2", "R3", "R4", "R5", "R6", "R7", "R8", "R9", "R10", "none"};
  out["rows"] = m;
  out["accuracy"] = n ? static_cast<double>(right) / n : 0.0;
  out["accuracy_without_R2_R3"] = n_no23 ? static_cast<double>(right_no23) / n_no23 : 0.0;
  out["n"] = n;
  return out;
}

json latency(const std::vector<double>& v) {
  json j;
  j["n"] = v.size();
  j["p50_ms"] = v.empty() ? 0.0 : percentile(v, 50);
  j["p95_ms"] = v.empty() ? 0.0 : percentile(v, 95);
  return j;
}

}  // namespace

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

json trial_row(const TrialResult& r) {
  json j;
  const TrialSpec& s = r.spec;
  j["index"] = s.index;
  j["seed"] = s.seed;
  j["controller"] = s.controller;
  j["quiet"] = s.quiet;
  if (!s.quiet) {
    j["region"] = region_name(s.region);
    j["class"] = class_name(s.magnitude_class);
    j["magnitude_Nm"] = r.true_Nm;
    j["from_deg"] = s.from_deg;
    j["duration_s"] = s.duration_s;
    j["t_push_s"] = s.t_push_s;
    j["offset_m"] = s.offset_m;
    j["supply_bound_ms"] = r.supply_bound_ms;
    if (r.classified) j["magnitude_inputs"] = r.magnitude_inputs;
    j["extras"] = nlohmann::json::array();
    for (const TrialResult::Extra& x : r.extras)
      j["extras"].push_back({{"t_ms", x.t_ms}, {"est_Nm", x.est_Nm}, {"kept", x.kept}});
    j["current"] = {{"detected", r.current.detected},
                    {"latency_ms", r.current.latency_ms},
                    {"sagittal_dir", r.current.sagittal_dir},
                    {"coronal_dir", r.current.coronal_dir}};
    j["imu"] = {{"detected", r.imu.detected},
                {"latency_ms", r.imu.latency_ms},
                {"sagittal_dir", r.imu.sagittal_dir},
                {"coronal_dir", r.imu.coronal_dir}};
    j["region_rules"] = region_name(r.rule_region);
    j["region_lda"] = region_name(r.lda_region);
    j["est_Nm"] = r.est_Nm;
    j["ankle_sum_peak_Nm"] = r.ankle_sum_peak_Nm;
    j["window_gyro_peak_radps"] = r.window_gyro_peak_radps;
    j["features"] = r.features;
    j["est_class"] = class_name(r.est_class);
    j["imu_est_Nm"] = r.imu_est_Nm;
    j["imu_est_class"] = class_name(r.imu_est_class);
    j["imu_region"] = region_name(r.imu_region);
    j["counter_ms"] = r.counter_ms;
    j["fall_ms"] = r.fall_ms;
    j["saturated"] = r.saturated;
    j["slip"] = r.slip;
    j["extra_onsets"] = r.extra_onsets;
    j["extra_events"] = r.extra_events;
  } else {
    j["length_s"] = s.length_s;
  }
  j["false_alarms"] = {{"current", r.current.false_alarms}, {"imu", r.imu.false_alarms}};
  j["quiet_s"] = r.quiet_s;
  j["fallen"] = r.fallen;
  j["max_tilt_deg"] = r.max_tilt_deg;
  j["steps"] = r.steps;
  j["baseline_relearned"] = r.baseline_relearned;
  j["baseline_relearn_refused"] = r.baseline_relearn_refused;
  j["baseline_relearn_shift_Nm"] = r.baseline_relearn_shift_Nm;
  j["baseline_relearn_ms"] = r.baseline_relearn_ms;
  j["health"] = {{"verdict_cycles", r.health_verdict_cycles},
                 {"verdicts", rt::health_names(r.health_bits)},
                 {"current_noise_peak", r.health_current_noise_peak},
                 {"current_noise_sigma_peak", r.health_current_sigma_peak},
                 {"imu_noise_peak", r.health_imu_noise_peak},
                 {"limp_spell_peak_s", r.health_limp_spell_peak_s}};
  if (r.sim_fault) j["sim_fault"] = r.fault_where;
  if (!r.series.empty()) {
    json& ser = j["series"];
    for (const SeriesPoint& p : r.series) {
      ser["t_s"].push_back(p.t_s);
      ser["counts_over"].push_back(p.counts_over);
      ser["supply_counts"].push_back(p.supply_counts);
      ser["sagittal_counts"].push_back(p.sagittal_counts);
      ser["coronal_counts"].push_back(p.coronal_counts);
      ser["detection_Nm"].push_back(p.detection_Nm);
      ser["imu_ratio"].push_back(p.imu_ratio);
      ser["imu_sagittal_Nm"].push_back(p.imu_sagittal_Nm);
      ser["imu_coronal_Nm"].push_back(p.imu_coronal_Nm);
      ser["pitch_rate"].push_back(p.pitch_rate);
      ser["roll_rate"].push_back(p.roll_rate);
      ser["state"].push_back(p.state);
      ser["sagittal_Nm"].push_back(p.sagittal_Nm);
      ser["coronal_Nm"].push_back(p.coronal_Nm);
      ser["cp_m"].push_back({p.cp_x, p.cp_y});
      ser["true_cp_m"].push_back({p.true_cp_x, p.true_cp_y});
      ser["com_m"].push_back({p.com_x, p.com_y});
      ser["sole_l_m"].push_back({p.foot_x[0], p.foot_y[0], p.foot_z[0]});
      ser["sole_r_m"].push_back({p.foot_x[1], p.foot_y[1], p.foot_z[1]});
      ser["feet_on"].push_back(p.feet_on);
    }
  }
  return j;
}

json summarize(const CampaignConfig& cfg, const std::vector<TrialResult>& results) {
  json out = json::object();
  for (const std::string& ctl : cfg.controllers) {
    std::vector<const TrialResult*> pushed;
    double quiet_s = 0;
    int fa_cur = 0, fa_imu = 0, fallen = 0, faults = 0, extra_onsets = 0, extra_events = 0;
    int steps = 0, stepped_trials = 0, health_trials = 0;
    uint32_t health_bits = 0;
    double cur_noise_peak = 0, cur_sigma_peak = 0, imu_noise_peak = 0, limp_spell_peak_s = 0;
    for (const TrialResult& r : results) {
      if (r.spec.controller != ctl) continue;
      health_trials += r.health_verdict_cycles > 0;
      health_bits |= r.health_bits;
      cur_noise_peak = std::max(cur_noise_peak, r.health_current_noise_peak);
      cur_sigma_peak = std::max(cur_sigma_peak, r.health_current_sigma_peak);
      imu_noise_peak = std::max(imu_noise_peak, r.health_imu_noise_peak);
      limp_spell_peak_s = std::max(limp_spell_peak_s, r.health_limp_spell_peak_s);
      steps += r.steps;
      stepped_trials += r.steps > 0;
      quiet_s += r.quiet_s;
      fa_cur += r.current.false_alarms;
      fa_imu += r.imu.false_alarms;
      fallen += r.fallen;
      faults += r.sim_fault;
      if (!r.spec.quiet && !r.sim_fault) {
        pushed.push_back(&r);
        extra_onsets += r.extra_onsets;
        extra_events += r.extra_events;
      }
    }
    json s;
    s["pushed_trials"] = pushed.size();
    s["fallen"] = fallen;
    s["sim_faults"] = faults;
    s["capture_steps"] = steps;  // a push the stance survives should take none
    s["trials_with_a_step"] = stepped_trials;
    json& reg = s["region"];
    reg["rules"] = confusion(pushed, &TrialResult::rule_region, cfg.regions);
    reg["lda"] = confusion(pushed, &TrialResult::lda_region, cfg.regions);
    reg["note"] =
        "R2/R3 are counted; the simulated waist is a servo with backlash, not rigid "
        "(docs/sim.md), so accuracy_without_R2_R3 is also given";

    // Magnitude class and N·m.
    int class_right = 0, class_n = 0;
    std::vector<std::vector<int>> class_conf(kClasses, std::vector<int>(kClasses + 1, 0));
    double sq = 0;
    int n_mag = 0;
    for (const TrialResult* r : pushed) {
      ++class_n;
      class_right += r->est_class == r->spec.magnitude_class;
      class_conf[r->spec.magnitude_class - 1]
                [r->est_class >= 1 && r->est_class <= 3 ? r->est_class - 1 : 3]++;
      if (r->current.detected && r->true_Nm > 0 && r->true_Nm <= cfg.saturation_Nm &&
          !r->saturated) {
        const double e = (r->est_Nm - r->true_Nm) / r->true_Nm;
        sq += e * e;
        ++n_mag;
      }
    }
    json cls;
    cls["accuracy"] = class_n ? static_cast<double>(class_right) / class_n : 0.0;
    cls["n"] = class_n;
    cls["columns"] = {"soft", "medium", "hard", "none"};
    for (int k = 0; k < kClasses; ++k) cls["rows"][class_name(k + 1)] = class_conf[k];
    s["magnitude_class"] = cls;
    s["magnitude_error"] = {{"rms_relative", n_mag ? std::sqrt(sq / n_mag) : 0.0},
                            {"n", n_mag},
                            {"below_Nm", cfg.saturation_Nm}};
    // The IMU-only estimate's (ImuOnlyDetector), on the same pushes and by the same rules.
    {
      int right = 0, n = 0, n_err = 0;
      double sq_imu = 0;
      for (const TrialResult* r : pushed) {
        ++n;
        right += r->imu_est_class == r->spec.magnitude_class;
        if (r->imu.detected && r->imu_est_class != 0 && r->true_Nm > 0 &&
            r->true_Nm <= cfg.saturation_Nm) {
          const double e = (r->imu_est_Nm - r->true_Nm) / r->true_Nm;
          sq_imu += e * e;
          ++n_err;
        }
      }
      s["imu_estimate"] = {
          {"magnitude_class_accuracy", n ? static_cast<double>(right) / n : 0.0},
          {"n", n},
          {"magnitude_error", {{"rms_relative", n_err ? std::sqrt(sq_imu / n_err) : 0.0},
                               {"n", n_err},
                               {"below_Nm", cfg.saturation_Nm}}}};
    }

    // Detection latency: each detector on what it detected, and both on the pushes both did.
    std::vector<double> lat_cur, lat_imu, both_cur, both_imu, both_ratio, bound;
    int det_cur = 0, det_imu = 0, dir_right = 0, dir_n = 0;
    for (const TrialResult* r : pushed) {
      if (r->current.detected) {
        ++det_cur;
        lat_cur.push_back(r->current.latency_ms);
      }
      if (r->imu.detected) {
        ++det_imu;
        lat_imu.push_back(r->imu.latency_ms);
      }
      if (r->supply_bound_ms >= 0) bound.push_back(r->supply_bound_ms);
      if (r->current.detected && r->imu.detected) {
        both_cur.push_back(r->current.latency_ms);
        both_imu.push_back(r->imu.latency_ms);
        if (r->imu.latency_ms > 0) both_ratio.push_back(r->current.latency_ms / r->imu.latency_ms);
      }
      if (r->classified) {
        const bool coronal = r->spec.region == 9 || r->spec.region == 10;
        ++dir_n;
        dir_right += coronal ? r->current.coronal_dir == expected_coronal(r->spec.from_deg)
                             : r->current.sagittal_dir == expected_sagittal(r->spec.from_deg);
      }
    }
    json det;
    det["current"] = latency(lat_cur);
    det["current"]["detected"] = det_cur;
    det["imu"] = latency(lat_imu);
    det["imu"]["detected"] = det_imu;
    det["both_detected"] = {{"current", latency(both_cur)}, {"imu", latency(both_imu)}};
    // What no current-based detector can beat: a sensed servo's true supply current one ADC
    // count off its value at the push's start (no filter, no noise).
    det["supply_one_count"] = latency(bound);
    const double p50i = both_imu.empty() ? 0 : percentile(both_imu, 50);
    const double p95i = both_imu.empty() ? 0 : percentile(both_imu, 95);
    det["ratio_p50"] = p50i > 0 ? percentile(both_cur, 50) / p50i : 0.0;
    det["ratio_p95"] = p95i > 0 ? percentile(both_cur, 95) / p95i : 0.0;
    // Push by push: the median of each push's current / IMU latency (the ratio of the p50s
    // above is the goal's measure; this one says how the two detectors compare on one push).
    det["paired_ratio_p50"] = both_ratio.empty() ? 0.0 : percentile(both_ratio, 50);
    s["detection"] = det;
    s["direction_accuracy"] = dir_n ? static_cast<double>(dir_right) / dir_n : 0.0;
    const double minutes = quiet_s / 60.0;
    s["false_alarms"] = {{"quiet_minutes", minutes},
                         {"current", fa_cur},
                         {"imu", fa_imu},
                         {"current_per_min", minutes > 0 ? fa_cur / minutes : 0.0},
                         {"imu_per_min", minutes > 0 ? fa_imu / minutes : 0.0}};
    // One event per push: what followed the push's detection within the trial.
    const double n_pushed = pushed.empty() ? 1.0 : static_cast<double>(pushed.size());
    s["extra"] = {{"onsets", extra_onsets},
                  {"events", extra_events},
                  {"onsets_per_trial", extra_onsets / n_pushed},
                  {"events_per_trial", extra_events / n_pushed},
                  {"after_push_s", cfg.after_push_s}};
    // SensorHealth on healthy frames (quiet and pushed): any verdict is a false one.
    s["sensor_health"] = {{"trials_with_a_verdict", health_trials},
                          {"verdicts", rt::health_names(health_bits)},
                          {"current_noise_peak", cur_noise_peak},
                          {"current_noise_sigma_peak", cur_sigma_peak},
                          {"imu_noise_peak", imu_noise_peak},
                          {"limp_spell_peak_s", limp_spell_peak_s}};
    out[ctl] = s;
  }
  return out;
}

std::string summary_text(const json& summary) {
  std::ostringstream os;
  char b[1024];
  for (const auto& [ctl, s] : summary.items()) {
    std::snprintf(
        b, sizeof b,
        "controller %s: %d pushed trials, %d fallen\n"
        "  region accuracy: rules %.3f (without R2/R3 %.3f), trained %.3f (without R2/R3 %.3f)\n"
        "  magnitude class accuracy %.3f; magnitude RMS relative error %.3f (n=%d, <= %.1f N·m)\n"
        "  detection: current %d p50 %.1f p95 %.1f ms; imu %d p50 %.1f p95 %.1f ms; "
        "ratio (both detected) p50 %.2f p95 %.2f, push by push p50 %.2f\n"
        "  bound: a supply current 1 count off p50 %.1f p95 %.1f ms\n"
        "  direction accuracy %.3f; false alarms in %.2f min: current %d, imu %d\n"
        "  after the detected push (%.1f s): %d more onsets, %d kept as pushes (%.3f a trial)\n"
        "  sensor health on these healthy frames: %d trials with a verdict; noise tests' peaks "
        "%.2f (current), %.2f (current sigma), %.2f (imu) of their bounds; the limp test's "
        "longest spell %.3f s\n",
        ctl.c_str(), s["pushed_trials"].get<int>(), s["fallen"].get<int>(),
        s["region"]["rules"]["accuracy"].get<double>(),
        s["region"]["rules"]["accuracy_without_R2_R3"].get<double>(),
        s["region"]["lda"]["accuracy"].get<double>(),
        s["region"]["lda"]["accuracy_without_R2_R3"].get<double>(),
        s["magnitude_class"]["accuracy"].get<double>(),
        s["magnitude_error"]["rms_relative"].get<double>(), s["magnitude_error"]["n"].get<int>(),
        s["magnitude_error"]["below_Nm"].get<double>(),
        s["detection"]["current"]["detected"].get<int>(),
        s["detection"]["current"]["p50_ms"].get<double>(),
        s["detection"]["current"]["p95_ms"].get<double>(),
        s["detection"]["imu"]["detected"].get<int>(), s["detection"]["imu"]["p50_ms"].get<double>(),
        s["detection"]["imu"]["p95_ms"].get<double>(), s["detection"]["ratio_p50"].get<double>(),
        s["detection"]["ratio_p95"].get<double>(),
        s["detection"]["paired_ratio_p50"].get<double>(),
        s["detection"]["supply_one_count"]["p50_ms"].get<double>(),
        s["detection"]["supply_one_count"]["p95_ms"].get<double>(),
        s["direction_accuracy"].get<double>(), s["false_alarms"]["quiet_minutes"].get<double>(),
        s["false_alarms"]["current"].get<int>(), s["false_alarms"]["imu"].get<int>(),
        s["extra"]["after_push_s"].get<double>(), s["extra"]["onsets"].get<int>(),
        s["extra"]["events"].get<int>(), s["extra"]["events_per_trial"].get<double>(),
        s["sensor_health"]["trials_with_a_verdict"].get<int>(),
        s["sensor_health"]["current_noise_peak"].get<double>(),
        s["sensor_health"]["current_noise_sigma_peak"].get<double>(),
        s["sensor_health"]["imu_noise_peak"].get<double>(),
        s["sensor_health"]["limp_spell_peak_s"].get<double>());
    os << b;
  }
  return os.str();
}

}  // namespace poise::campaign
