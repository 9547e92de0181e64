#include "rt/poised/poised_report.hpp"

#include "drivers/faults/faulty_robot.hpp"
#include "estimators/push/estimate_names.hpp"

namespace poise {

void add_faults_report(nlohmann::json& report, const faults::FaultyRobot& faulty,
                       double fallen_t_s) {
  nlohmann::json list = nlohmann::json::array();
  const auto rel_s = [&](int64_t ns) -> nlohmann::json {
    if (ns < 0) return nullptr;
    return static_cast<double>(ns - faulty.t0_ns()) * 1e-9;
  };
  for (int i = 0; i < faulty.count(); ++i) {
    const faults::FaultSpec& f = faulty.spec(i);
    const faults::FaultOutcome& o = faulty.outcome(i);
    nlohmann::json j;
    j["spec"] = f.text;
    j["device"] = f.device;
    j["kind"] = faults::fault_kind_name(f.kind);
    j["sensor_fault"] = faults::is_sensor_fault(f);
    j["started"] = o.started;
    j["t_s"] = f.t_s;
    j["dur_s"] = f.dur_s > 0 ? nlohmann::json(f.dur_s) : nlohmann::json(nullptr);
    j["ended_s"] = rel_s(o.end_ns);
    j["detected"] = o.detected_ns >= 0;
    j["detected_after_ms"] = o.detected_ns >= 0 && o.start_ns >= 0
                                 ? nlohmann::json(static_cast<double>(o.detected_ns - o.start_ns) * 1e-6)
                                 : nlohmann::json(nullptr);
    j["safe_mode_reasons"] = safe_reason_names(o.reasons_caused);
    j["health"] = health_names(o.health_caused);
    j["overran"] = o.overran;
    j["device_lost"] = o.device_lost;
    j["safe_mode_left"] = o.ended && o.safe_mode_left;
    j["safe_mode_left_s"] = rel_s(o.safe_mode_left_ns);
    j["recovery_ms"] = o.safe_mode_left_ns >= 0 && o.end_ns >= 0
                           ? nlohmann::json(static_cast<double>(o.safe_mode_left_ns - o.end_ns) * 1e-6)
                           : nlohmann::json(nullptr);
    j["fell"] = o.started && fallen_t_s >= 0 && fallen_t_s >= f.t_s;
    list.push_back(j);
  }
  report["faults"] = list;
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
    if (e.withdrawn) j["withdrawn"] = true;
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
