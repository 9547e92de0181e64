#include "policy/balance/policy_joints.hpp"

#include <algorithm>

#include "rt/config_error.hpp"

namespace poise::policy {

int PolicyJoints::index(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

PolicyJoints policy_joints(const model::RobotModel& m) {
  const std::string& path = m.yaml_path;
  PolicyJoints pj;
  pj.nq = m.nq();  // at most kMaxJoints: checked by the model
  for (int i = 0; i < pj.nq; ++i) {
    const model::Joint& J = m.joints[static_cast<size_t>(i)];
    pj.names.push_back(J.name);
    pj.lower_rad[i] = J.lower_rad;
    pj.upper_rad[i] = J.upper_rad;
    pj.velocity_radps[i] = J.velocity_rad_s;
    if (!(pj.velocity_radps[i] > 0)) {
      throw ConfigError(m.urdf_path, "joint " + J.name + " limit velocity", "must be > 0");
    }
  }
  // The model found each leg's six joints from its foot up the tree, in LegJoint order.
  for (int leg = 0; leg < 2; ++leg) {
    for (int s = 0; s < kLegSlots; ++s) pj.leg[leg][s] = m.legs[static_cast<size_t>(leg)].q[s];
  }
  pj.waist_yaw = pj.index("waist_yaw");

  for (int i = 0; i < pj.nq; ++i) {
    const std::string& n = pj.names[i];
    std::string other = n;
    if (n.rfind("l_", 0) == 0) other[0] = 'r';
    if (n.rfind("r_", 0) == 0) other[0] = 'l';
    const int mi = pj.index(other);
    if (mi < 0) throw ConfigError(path, "joints", n + " has no mirrored joint " + other);
    pj.mirror[i] = mi;
    pj.mirror_sign[i] = (ends_with(n, "_roll") || ends_with(n, "_yaw")) ? -1.0 : 1.0;
  }
  const std::vector<double>& standing = m.standing();  // within the limits: checked by the model
  for (int i = 0; i < pj.nq; ++i) pj.standing_rad[i] = standing[static_cast<size_t>(i)];
  return pj;
}

PolicyJoints load_policy_joints(const std::string& robot_yaml_path) {
  return policy_joints(model::load_robot_model(robot_yaml_path));
}

}  // namespace poise::policy
