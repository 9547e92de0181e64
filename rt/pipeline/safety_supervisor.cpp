#include "rt/pipeline/safety_supervisor.hpp"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace poise::rt {

std::vector<std::string> safe_reason_names(uint32_t r) {
  std::vector<std::string> out;
  if (r & kSafeEstimateUnsafe) out.emplace_back("estimate_unsafe");
  if (r & kSafePolicyNonFinite) out.emplace_back("policy_non_finite");
  if (r & kSafeOverruns) out.emplace_back("overruns");
  if (r & kSafeFallen) out.emplace_back("fallen");
  if (r & kSafeDriverFault) out.emplace_back("driver_fault");
  if (r & kSafeSensorFrozen) out.emplace_back("sensor_frozen");
  if (r & kSafeServoLimp) out.emplace_back("servo_limp");
  if (r & kSafeSensorNoisy) out.emplace_back("sensor_noisy");
  return out;
}

std::vector<std::string> safe_reason_bit_names() {
  std::vector<std::string> out;
  // The reasons are consecutive bits from bit 0: the first bit without a name ends the table.
  for (uint32_t bit = 0; bit < 32; ++bit) {
    std::vector<std::string> name = safe_reason_names(1u << bit);
    if (name.empty()) break;
    out.push_back(std::move(name.front()));
  }
  return out;
}

std::vector<std::string> health_names(uint32_t h) {
  std::vector<std::string> out;
  if (h & kHealthCurrentFrozen) out.emplace_back("current_frozen");
  if (h & kHealthImuFrozen) out.emplace_back("imu_frozen");
  if (h & kHealthServoLimp) out.emplace_back("servo_limp");
  if (h & kHealthJointsNonFinite) out.emplace_back("joints_non_finite");
  if (h & kHealthJointsUnusable) out.emplace_back("joints_unusable");
  if (h & kHealthCurrentNoisy) out.emplace_back("current_noisy");
  if (h & kHealthImuNoisy) out.emplace_back("imu_noisy");
  return out;
}


uint32_t SafetySupervisor::step(int64_t t_ns, const Estimate& est, const PolicyOutput& pol,
                                bool overran, bool driver_fault, uint32_t health) {
  consecutive_overruns_ = overran ? consecutive_overruns_ + 1 : 0;
  uint32_t now = 0;
  if (est.flags & (kEstimateUnsafe & ~kEstFallen)) now |= kSafeEstimateUnsafe;
  if (est.flags & kEstFallen) now |= kSafeFallen;
  if (consecutive_overruns_ >= config_.max_consecutive_overruns) now |= kSafeOverruns;
  if (driver_fault) now |= kSafeDriverFault;
  if (health & (kHealthCurrentFrozen | kHealthImuFrozen)) now |= kSafeSensorFrozen;
  if (health & kHealthServoLimp) now |= kSafeServoLimp;
  if (health & (kHealthCurrentNoisy | kHealthImuNoisy)) now |= kSafeSensorNoisy;
  for (int j = 0; j < pol.n_joints; ++j) {
    if (!std::isfinite(pol.q_target_rad[j])) {
      now |= kSafePolicyNonFinite;
      break;
    }
  }
  reasons_ever_ |= now;

  if (now != 0) {
    if (!safe_) ++entries_;
    safe_ = true;
    reasons_ = now;
    clearing_ = false;
  } else if (safe_) {
    if (!clearing_) {
      clearing_ = true;
      clear_since_ns_ = t_ns;
    }
    if (static_cast<double>(t_ns - clear_since_ns_) * 1e-9 >= config_.recover_hold_s) {
      safe_ = false;
      reasons_ = 0;
      clearing_ = false;
    }
  }
  return safe_ ? reasons_ : 0;
}

}  // namespace poise::rt
