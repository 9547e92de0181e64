#pragma once
// The fixed order of one control cycle, and nothing else:
//
//   read (driver) → sensor health → estimate → policy → safety → limit → write (driver)
//
// The stages are plain objects behind small interfaces (RobotIo, EstimatorStage, PolicyStage);
// the pipeline owns the order, the safe stance, and the last word on limits. It knows nothing
// of threads, DDS or files: the caller hands each cycle's CycleRecord to whoever records or
// publishes it (poised keeps the report's push events, rt/poised/push_event_log.hpp). init may
// allocate; step may not.

#include <array>
#include <cstdint>
#include <string>

#include "drivers/io/robot_io.hpp"
#include "estimators/push/estimator_stage.hpp"
#include "policy/balance/policy_stage.hpp"
#include "rt/pipeline/cycle_record.hpp"
#include "rt/fixed_rate_loop.hpp"
#include "rt/pipeline/output_limiter.hpp"
#include "rt/pipeline/safety_supervisor.hpp"
#include "rt/pipeline/sensor_health.hpp"

namespace poise::rt {

struct PipelineConfig {
  double rate_hz = 1000;
  JointLimits limits;                                // from the robot description
  std::array<double, kMaxJoints> safe_stance_rad{};  // held in safe mode (the standing pose)
  SafetyConfig safety;
  HealthConfig health;
  HealthChannels channels;  // the current channels' idle draw, for SensorHealth
};

class Pipeline final {
 public:
  // Not RT-safe. The referenced stages must outlive the pipeline.
  void init(const PipelineConfig& config, RobotIo& io, EstimatorStage& estimator,
            PolicyStage& policy, const std::string& source);

  // RT-safe. Runs one cycle; overran: the previous cycle missed its deadline.
  void step(const CycleInfo& cycle, bool overran, CycleRecord& out);

  const SafetySupervisor& safety() const { return safety_; }
  const SensorHealth& health() const { return health_; }
  const OutputLimiter& limiter() const { return limiter_; }
  uint32_t driver_faults() const { return driver_faults_; }
  int64_t first_fault_ns() const { return first_fault_ns_; }

 private:
  PipelineConfig config_;
  RobotIo* io_ = nullptr;
  EstimatorStage* estimator_ = nullptr;
  PolicyStage* policy_ = nullptr;
  SafetySupervisor safety_;
  SensorHealth health_;
  SensorFrame checked_;  // the frame as the estimator sees it (SensorHealth's flags added)
  OutputLimiter limiter_;
  JointCommand last_cmd_;
  std::array<double, kMaxJoints> tau_model_Nm_{};  // the last estimate's gravity torque
  std::size_t n_tau_model_ = 0;                    // its joints (0: none yet)
  double dt_s_ = 0.001;
  uint32_t driver_faults_ = 0;
  int64_t first_fault_ns_ = -1;
};

}  // namespace poise::rt
