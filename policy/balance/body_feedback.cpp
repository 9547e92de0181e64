#include "policy/balance/body_feedback.hpp"

#include <algorithm>

namespace poise::policy {

void BodyFeedback::add(const PolicyJoints& pj, const Estimate& est, bool boost, PushHeight height,
                       JointVec& q_d) const {
  const double m = s_.max_rad;
  const double dp = ref_.init ? pitch_tilt_rad(est) - ref_.pitch_rad : 0.0;
  const double dr = ref_.init ? roll_tilt_rad(est) - ref_.roll_rad : 0.0;
  const double db = s_.deadband_radps;
  const auto beyond = [db](double v) { return v > db ? v - db : v < -db ? v + db : 0.0; };
  const double wp = beyond(pitch_rate_radps(est)), wr = beyond(roll_rate_radps(est));
  // A low push (push_height.hpp) gets its own pitch gains and no boost; the boost waits for the
  // verdict that the push is high.
  const bool low = height == PushHeight::kLow;
  const double kd = low ? s_.low_ankle_kd_pitch
                        : s_.ankle_kd_pitch +
                              (boost && height == PushHeight::kHigh ? s_.push_ankle_kd_pitch : 0.0);
  const double ankle_pitch = std::clamp(s_.ankle_kp_pitch * dp + kd * wp, -m, m);
  const double hip_pitch = std::clamp((low ? s_.low_hip_kd_pitch : s_.hip_kd_pitch) * wp, -m, m);
  const double ankle_roll = std::clamp(s_.ankle_kp_roll * dr + s_.ankle_kd_roll * wr, -m, m);
  const double hip_roll = std::clamp(s_.hip_kd_roll * wr, -m, m);
  for (int leg = 0; leg < 2; ++leg) {
    q_d[pj.leg[leg][kAnklePitch]] += ankle_pitch;
    q_d[pj.leg[leg][kHipPitch]] += hip_pitch;
    q_d[pj.leg[leg][kAnkleRoll]] += ankle_roll;
    q_d[pj.leg[leg][kHipRoll]] += hip_roll;
  }
}

}  // namespace poise::policy
