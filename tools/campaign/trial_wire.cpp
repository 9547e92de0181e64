#include "tools/campaign/trial_wire.hpp"

#include <nlohmann/json.hpp>

namespace poise::campaign {

// Every field, in declaration order: a field left out here would differ between one process and
// N ranks, which the two-rank test (tests/tools_campaign) and the round trip test catch.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrialSpec, index, seed, quiet, region, magnitude_class,
                                   magnitude_Nm, from_deg, duration_s, t_push_s, offset_m,
                                   length_s, controller, record)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SeriesPoint, t_s, counts_over, supply_counts, sagittal_counts,
                                   coronal_counts, sagittal_dif, coronal_dif, sagittal_Nm,
                                   coronal_Nm, pitch_rate, roll_rate, detection_Nm, imu_ratio,
                                   imu_sagittal_Nm, imu_coronal_Nm,
                                   state, cp_x, cp_y, true_cp_x, true_cp_y, com_x, com_y, foot_x,
                                   foot_y, foot_z, feet_on)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DetectorOutcome, detected, latency_ms, false_alarms,
                                   sagittal_dir, coronal_dir)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrialResult::Extra, t_ms, est_Nm, kept)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrialResult, spec, sim_fault, fault_where, fallen, max_tilt_deg,
                                   true_Nm, quiet_s, current, imu, supply_bound_ms, classified,
                                   extra_onsets, extra_events, extras, rule_region, lda_region,
                                   reported_region, est_Nm, est_class, imu_est_Nm,
                                   imu_est_class, imu_region, counter_ms, fall_ms, saturated, slip,
                                   ankle_sum_peak_Nm, window_gyro_peak_radps, features,
                                   magnitude_inputs, quiet_peak_imu, quiet_peak_current_Nm,
                                   quiet_peak_current_roll_Nm, quiet_peak_direction_Nm, onset_change,
                                   health_verdict_cycles, health_bits,
                                   health_current_noise_peak, health_current_sigma_peak,
                                   health_imu_noise_peak,
                                   health_limp_spell_peak_s, series,
                                   first_swing_deg, second_swing_deg, end_tilt_deg, end_turn_deg,
                                   second_swing,
                                   final_state, standing_s, steps, step_decision_ms, step_placed_ms,
                                   step_touchdown_ms, feet_down_at_end, stance_at_end,
                                   feet_apart_error_m, returned_to_standing,
                                   baseline_relearned, baseline_relearn_refused,
                                   baseline_relearn_shift_Nm, baseline_relearn_ms)

std::string encode_results(const std::vector<std::pair<std::size_t, TrialResult>>& results) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& [i, r] : results) j.push_back({{"i", i}, {"r", r}});
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(j);
  return {bytes.begin(), bytes.end()};
}

std::vector<std::pair<std::size_t, TrialResult>> decode_results(const std::string& bytes) {
  const nlohmann::json j = nlohmann::json::from_cbor(bytes);
  std::vector<std::pair<std::size_t, TrialResult>> out;
  for (const nlohmann::json& e : j) out.emplace_back(e.at("i").get<std::size_t>(), e.at("r").get<TrialResult>());
  return out;
}

}  // namespace poise::campaign
