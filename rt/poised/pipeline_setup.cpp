#include "rt/poised/pipeline_setup.hpp"

#ifdef POISE_HAVE_HW
#include "drivers/hw/hw_robot_config.hpp"
#endif

namespace poise {

rt::JointLimits joint_limits(const model::RobotModel& model) {
  rt::JointLimits limits;
  limits.n_joints = static_cast<uint16_t>(model.nq());
  for (int j = 0; j < model.nq(); ++j) {
    limits.q_min_rad[j] = model.joints[j].lower_rad;
    limits.q_max_rad[j] = model.joints[j].upper_rad;
    limits.v_max_radps[j] = model.joints[j].velocity_rad_s;
  }
  return limits;
}

rt::HealthChannels health_channels(const model::RobotModel& model, const est::EstimatorConfig& ecfg,
                                   const policy::PolicyJoints& joints) {
  rt::HealthChannels ch;
  ch.n_channels = ecfg.current.n_channels;
  for (int c = 0; c < ecfg.current.n_channels; ++c) {
    // The count the ADC shows for the servo's idle draw.
    const est::ChannelCalibration& cal = ecfg.current.cal[static_cast<std::size_t>(c)];
    ch.idle_counts[static_cast<std::size_t>(c)] = cal.counts(cal.idle_A);
    ch.counts_per_A[static_cast<std::size_t>(c)] = cal.counts_per_A();
    ch.filter_tau_s[static_cast<std::size_t>(c)] = cal.filter_tau_s;
    ch.joint[static_cast<std::size_t>(c)] = ecfg.channel_joint[static_cast<std::size_t>(c)];
    ch.Nm_per_A[static_cast<std::size_t>(c)] = cal.torque_constant_Nm_per_A;
    const int j = ch.joint[static_cast<std::size_t>(c)];
    ch.leg[static_cast<std::size_t>(c)] = j >= 0 && j < model.nq() ? model.joints[static_cast<std::size_t>(j)].leg : -1;
    ch.max_counts = cal.max_counts();
  }
  // Each channel's partner: the channel of its joint's mirror image (the other leg's).
  ch.partner.fill(-1);
  const auto& chans = model.current_channels;
  for (std::size_t a = 0; a < chans.size() && a < kMaxCurrentChannels; ++a) {
    const int m = joints.mirror[static_cast<std::size_t>(chans[a].joint)];
    for (std::size_t b = 0; b < chans.size() && b < kMaxCurrentChannels; ++b)
      if (b != a && chans[b].joint == m) ch.partner[a] = static_cast<int>(b);
  }
  return ch;
}

rt::PipelineConfig make_pipeline_config(const PoisedConfig& cfg, const model::RobotModel& model,
                                        const est::EstimatorConfig& ecfg,
                                        const policy::PolicyJoints& joints) {
  rt::PipelineConfig pc;
  pc.rate_hz = cfg.rate_hz;
  pc.safety = cfg.safety;
  pc.health = cfg.health;
  pc.limits = joint_limits(model);
  const auto& standing = model.standing();
  for (int j = 0; j < model.nq(); ++j) pc.safe_stance_rad[j] = standing[j];
  pc.channels = health_channels(model, ecfg, joints);
  return pc;
}

faults::FaultTiming fault_timing(const PoisedConfig& cfg, const model::RobotModel& model,
                                  const rt::HealthChannels& channels) {
  faults::FaultTiming ft;
#ifdef POISE_HAVE_HW
  if (!cfg.hw.empty()) {
    const hw::HwRobotConfig hc = hw::load_hw_robot_config(cfg.hw, model);
    ft.current_max_age_ns = hc.current_max_age_ns;
    ft.imu_max_age_ns = hc.imu_max_age_ns;
    ft.joints_max_age_ns = hc.joints_max_age_ns;
    ft.device_lost_after_ns = hc.device_lost_after_ns;
  }
#else
  (void)cfg;
  (void)model;
#endif
  ft.current_max_counts = channels.max_counts;
  ft.current_counts_per_A = channels.counts_per_A;
  return ft;
}

}  // namespace poise
