#pragma once
// Decides, every cycle, whether the pipeline may follow the policy or must hold its safe
// stance, and says why. Inputs that went stale or missing, an estimate the estimator flagged
// unsafe, a policy target that is not finite, overruns in a row, a frozen sensor or a limp servo
// (SensorHealth): each is a reason (bits).
// Leaving safe mode needs the reasons gone for a configured hold time, so a flickering input
// cannot toggle the robot between poses. RT-safe.

#include <cstdint>
#include <string>
#include <vector>

#include "estimators/push/estimate.hpp"
#include "policy/balance/policy_output.hpp"
#include "rt/pipeline/sensor_health.hpp"

namespace poise::rt {

enum SafeReason : uint32_t {
  kSafeEstimateUnsafe = 1u << 0,  // the estimator flagged its input (see Estimate::flags)
  kSafePolicyNonFinite = 1u << 1,
  kSafeOverruns = 1u << 2,        // max_consecutive_overruns reached
  kSafeFallen = 1u << 3,
  kSafeDriverFault = 1u << 4,     // the driver reported a fault (e.g. the simulator diverged)
  kSafeSensorFrozen = 1u << 5,    // current counts or IMU values repeat exactly (SensorHealth)
  kSafeServoLimp = 1u << 6,       // a loaded servo's current fell to idle and stays (SensorHealth)
  kSafeSensorNoisy = 1u << 7,     // current counts or IMU values jump like noise (SensorHealth)
};

struct SafetyConfig {
  int max_consecutive_overruns = 5;
  double recover_hold_s = 0.5;  // reasons absent this long before leaving safe mode
};

// The reasons' and SensorHealth's bits by name ("estimate_unsafe", "current_frozen", ...), for
// reports. Not RT.
std::vector<std::string> safe_reason_names(uint32_t reasons);
// The same names indexed by bit (bit 0 first), for the telemetry status's table. Not RT.
std::vector<std::string> safe_reason_bit_names();
std::vector<std::string> health_names(uint32_t health);

class SafetySupervisor final {
 public:
  void init(const SafetyConfig& c) { config_ = c; }

  // RT-safe. Returns the active reasons (0: follow the policy). health: SensorHealth's bits.
  uint32_t step(int64_t t_ns, const Estimate& est, const PolicyOutput& pol, bool overran,
                bool driver_fault, uint32_t health = 0);

  bool in_safe_mode() const { return safe_; }
  uint32_t reasons() const { return reasons_; }
  uint64_t entries() const { return entries_; }
  uint32_t reasons_ever() const { return reasons_ever_; }  // union of every reason seen

 private:
  SafetyConfig config_;
  bool safe_ = false;
  uint32_t reasons_ = 0;
  uint32_t reasons_ever_ = 0;
  uint64_t entries_ = 0;
  int consecutive_overruns_ = 0;
  bool clearing_ = false;       // reasons absent since clear_since_ns_
  int64_t clear_since_ns_ = 0;
};

}  // namespace poise::rt
