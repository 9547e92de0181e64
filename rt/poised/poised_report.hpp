#pragma once
// The parts of poised's JSON report beyond loop timing: what the simulator saw (ground truth,
// the pushes applied), and the pushes the estimator detected, matched to the true ones for
// detect_latency_ms. Not RT: runs after the loop.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rt/pipeline/pipeline.hpp"

namespace poise {

// A push that really happened (the simulator's log), for matching detections.
struct TruePush {
  double t_s = 0;
  std::string region;
  std::string direction;
  double magnitude_Nm = 0;
};

namespace faults {
class FaultyRobot;
}

using rt::health_names;
using rt::safe_reason_names;

// faults: for each injected fault, when it started and ended (s from the run's start),
// detected_after_ms, the safe-mode reasons and health bits it caused, whether and when safe
// mode was left after it ended, whether it lost a device, and whether the robot fell after it
// started (fallen_t_s: the simulator's first fall, -1 none).
void add_faults_report(nlohmann::json& report, const faults::FaultyRobot& faulty,
                       double fallen_t_s);

// events: every detection, with the true push it belongs to (the latest one that started at
// most 1 s before it) and the latency from that push's start.
void add_events_report(nlohmann::json& report, const rt::Pipeline& pipeline,
                       const std::vector<TruePush>& truth);

}  // namespace poise

#ifdef POISE_HAVE_SIM
#include "drivers/sim/sim_robot.hpp"
namespace poise {
// fallen, max_tilt_deg, pushes (the simulator's log); fills truth for add_events_report.
void add_sim_report(nlohmann::json& report, const sim::SimRobot& robot,
                    std::vector<TruePush>& truth);
}  // namespace poise
#endif
