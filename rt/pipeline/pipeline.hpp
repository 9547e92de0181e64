#pragma once
// The fixed order of one control cycle, and nothing else:
//
//   read (driver) → sensor health → estimate → policy → safety → limit → write (driver)
//
// The stages are plain objects behind small interfaces (RobotIo, EstimatorStage, PolicyStage);
// the pipeline owns the order, the safe stance, and the last word on limits. It knows nothing
// of threads, DDS or files: the caller hands each cycle's CycleRecord to whoever records or
// publishes it. init may allocate; step may not.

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

// Push detections for the report, kept in a fixed array (no allocation in the loop).
struct DetectedPush {
  int64_t t_ns = 0;
  PushRegion region = PushRegion::kNone;
  MagnitudeClass magnitude = MagnitudeClass::kNone;
  int8_t sagittal_dir = 0;
  int8_t coronal_dir = 0;
  double push_Nm = 0;
  bool classified = false;  // the estimator decided region and class (it takes a window)
  bool foot_slip = false;   // withdrawn: the estimator recognised a foot slip, not a push
  bool withdrawn = false;   // withdrawn: no larger than the onset threshold (kEstWithdrawn)
};

class Pipeline final {
 public:
  static constexpr int kMaxEvents = 1024;

  // Not RT-safe. The referenced stages must outlive the pipeline.
  void init(const PipelineConfig& config, RobotIo& io, EstimatorStage& estimator,
            PolicyStage& policy, const std::string& source);

  // RT-safe. Runs one cycle; overran: the previous cycle missed its deadline.
  void step(const CycleInfo& cycle, bool overran, CycleRecord& out);

  const SafetySupervisor& safety() const { return safety_; }
  const SensorHealth& health() const { return health_; }
  const OutputLimiter& limiter() const { return limiter_; }
  int event_count() const { return n_events_; }
  uint64_t events_dropped() const { return events_dropped_; }
  const DetectedPush& event(int i) const { return events_[i]; }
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
  double dt_s_ = 0.001;
  std::array<DetectedPush, kMaxEvents> events_{};
  int n_events_ = 0;
  uint64_t events_dropped_ = 0;
  int open_event_ = -1;  // the event of the push in progress, updated as it is classified
  uint32_t driver_faults_ = 0;
  int64_t first_fault_ns_ = -1;
};

}  // namespace poise::rt
