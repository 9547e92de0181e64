#pragma once
// The pipeline's configuration from poised's configuration and the parts' own: the joints'
// limits and the safe stance from the robot model, the safety and health settings, and the
// current channels as SensorHealth sees them (each one's idle draw through its calibration, its
// counts per ampere, the channel of its joint's mirror image). And the limits of the hardware a
// simulated fault stands in for (the hw YAML's max ages and device_lost_after_ms). One home for
// both, used by poised and by poise-campaign's fault trials. Not RT.

#include "drivers/faults/faulty_robot.hpp"
#include "estimators/model/robot_model.hpp"
#include "estimators/push/estimator_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "rt/pipeline/pipeline.hpp"
#include "rt/poised/poised_config.hpp"

namespace poise {

// The output limiter's limits: the robot model's joints (the URDF's within the servo's reach) and
// velocity limits. poised's pipeline and poise-campaign's trials limit with these.
rt::JointLimits joint_limits(const model::RobotModel& model);

// The current channels as SensorHealth sees them (also the estimation campaign's trials).
rt::HealthChannels health_channels(const model::RobotModel& model, const est::EstimatorConfig& ecfg,
                                   const policy::PolicyJoints& joints);

rt::PipelineConfig make_pipeline_config(const PoisedConfig& cfg, const model::RobotModel& model,
                                        const est::EstimatorConfig& ecfg,
                                        const policy::PolicyJoints& joints);

// The hw YAML's limits when the configuration names one (and this build has the hardware
// drivers), else HwRobotConfig's defaults; the current board's full scale and counts per ampere
// from its channels (health_channels()).
faults::FaultTiming fault_timing(const PoisedConfig& cfg, const model::RobotModel& model,
                                  const rt::HealthChannels& channels);

}  // namespace poise
