#include "rt/poised/poised_report.hpp"

#include "estimators/push/estimate_names.hpp"

namespace poise {

std::vector<std::string> safe_reason_names(uint32_t r) {
  std::vector<std::string> out;
  if (r & rt::kSafeEstimateUnsafe) out.emplace_back("estimate_unsafe");
  if (r & rt::kSafePolicyNonFinite) out.emplace_back("policy_non_finite");
  if (r & rt::kSafeOverruns) out.emplace_back("overruns");
  if (r & rt::kSafeFallen) out.emplace_back("fallen");
  if (r & rt::kSafeDriverFault) out.emplace_back("driver_fault");
  return out;
}

void add_events_report(nlohmann::json& report, const rt::Pipeline& pipeline,
                       const std::vector<TruePush>& truth) {
  nlohmann::json events = nlohmann::json::array();
  for (int i = 0; i < pipeline.event_count(); ++i) {
    const rt::DetectedPush& e = pipeline.event(i);
    const double t_s = static_cast<double>(e.t_ns) * 1e-9;
    nlohmann::json j = {{"t_s", t_s},
                        {"region", to_string(e.region)},
                        {"direction", direction_name(e.sagittal_dir, e.coronal_dir)},
                        {"magnitude_Nm", e.push_Nm},
                        {"class", to_string(e.magnitude)},
                        {"classified", e.classified}};
    if (e.foot_slip) j["foot_slip"] = true;
    const TruePush* match = nullptr;
    for (const TruePush& p : truth) {
      if (p.t_s <= t_s + 1e-9 && t_s - p.t_s <= 1.0) match = &p;
    }
    if (match) {
      j["detect_latency_ms"] = (t_s - match->t_s) * 1e3;
      j["true_region"] = match->region;
      j["true_direction"] = match->direction;
      j["true_magnitude_Nm"] = match->magnitude_Nm;
    }
    events.push_back(j);
  }
  report["events"] = events;
  report["events_dropped"] = pipeline.events_dropped();
}

#ifdef POISE_HAVE_SIM
void add_sim_report(nlohmann::json& report, const sim::SimRobot& robot,
                    std::vector<TruePush>& truth) {
  const sim::SimGroundTruth& g = robot.ground_truth();
  report["fallen"] = g.fallen;
  report["fallen_t_s"] = g.fallen_t_s;
  report["max_tilt_deg"] = g.max_tilt_deg;
  report["sim_time_s"] = g.t_s;
  report["realtime_slip_s"] = robot.realtime_slip_s();
  nlohmann::json pushes = nlohmann::json::array();
  for (const sim::PushRecord& p : robot.push_log()) {
    pushes.push_back({{"spec", p.spec},
                      {"t_s", p.t_s},
                      {"region", p.region},
                      {"direction", p.direction},
                      {"from_deg", p.from_deg},
                      {"body", p.body},
                      {"magnitude_Nm", p.magnitude_Nm},
                      {"force_N", p.force_N},
                      {"duration_s", p.duration_s},
                      {"applied", p.applied}});
    if (p.applied) truth.push_back({p.t_s, p.region, p.direction, p.magnitude_Nm});
  }
  report["pushes"] = pushes;
  if (robot.fault().active) {
    report["sim_fault"] = {{"t_s", robot.fault().t_s}, {"where", robot.fault().where.data()}};
  }
}
#endif

}  // namespace poise
