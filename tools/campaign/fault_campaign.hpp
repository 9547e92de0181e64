#pragma once
// poise-campaign --faults: every fault × {standing, 50 ms after a medium chest push} × seeds,
// against the same trials without the fault. Each trial runs poised's pipeline itself (sensor
// health, estimator, controller, safety supervisor, output limiter) on the simulated robot in
// lockstep, behind faults::FaultyRobot, on a virtual loop clock (an overrun advances it), so a
// trial is what `poised --driver sim --deterministic --fault ...` would do. Measured per trial:
// detection time, the safe-mode reasons, whether and when safe mode was left, falls, commands
// outside the joint and rate limits (checked independently of the limiter), a lost device.
// Not RT.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "drivers/faults/faulty_robot.hpp"

namespace poise::campaign {

struct FaultCampaignConfig {
  std::string poised_yaml;          // poised's configuration: the pipeline, the parts
  std::string controller;           // "" : the configuration's
  std::vector<std::string> faults;  // specs, T from the scenario's reference time
  int seeds = 3;
  uint64_t seed = 1;                // the first seed
  int threads = 0;
  bool progress = true;
  double t_ref_s = 2.0;    // standing: the fault starts here (+T); pushed: the push starts here
  double push_lead_s = 0.05;  // pushed: the fault starts this long after the push (+T)
  double after_s = 3.0;    // the trial runs this long after the reference time
  std::string push = "R1:medium";  // the pushed scenario's push (a sim preset)
};

// The standard set: every sensor fault of 0.3 s, each device dead for 0.3 s, limp hip, knee and
// ankle servos, overruns of 30 and 200 ms.
std::vector<std::string> standard_faults();

struct FaultTrial {
  std::string fault;     // the spec as given ("" : the trial without a fault)
  std::string scenario;  // standing | pushed
  uint64_t seed = 0;
  faults::FaultSpec spec;  // with its start in run time
  faults::FaultOutcome outcome;
  bool fell = false;
  double max_tilt_deg = 0;
  uint64_t commands_outside_limits = 0;
  uint64_t safe_mode_entries = 0;
  uint64_t overruns = 0;
  bool device_lost_ended_run = false;
  bool sim_unstable = false;
  double ended_s = 0;  // run time of the last cycle
};

// Throws ConfigError for a bad spec or configuration.
std::vector<FaultTrial> run_fault_campaign(const FaultCampaignConfig& cfg);
nlohmann::json fault_trial_row(const FaultTrial& t);
// Per fault and scenario: trials, detected, the largest detection time, falls against the same
// trials without the fault, commands outside limits, safe mode left, the largest recovery time.
nlohmann::json fault_summary(const FaultCampaignConfig& cfg, const std::vector<FaultTrial>& trials);
std::string fault_summary_text(const nlohmann::json& summary);

}  // namespace poise::campaign
