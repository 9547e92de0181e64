#include "policy/balance/policy_joints.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <filesystem>

#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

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

PolicyJoints load_policy_joints(const std::string& path) {
  const yaml::Fields root = yaml::Fields::load(path);
  const std::filesystem::path urdf_path = root.file_path("urdf");
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_path.string());
  if (!urdf) throw ConfigError(urdf_path.string(), "(file)", "cannot parse URDF");

  PolicyJoints pj;
  const yaml::Fields joints = root.list("joints", 1);
  if (joints.size() > static_cast<size_t>(kMaxJoints))
    joints.fail("", "more than kMaxJoints entries");
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const auto name = joints[k].get<std::string>("name");
    const urdf::JointConstSharedPtr uj = urdf->getJoint(name);
    if (!uj || uj->type != urdf::Joint::REVOLUTE || !uj->limits)
      throw ConfigError(urdf_path.string(), "joint " + name, "not a revolute joint with limits");
    const int i = pj.nq++;
    pj.names.push_back(name);
    pj.lower_rad[i] = uj->limits->lower;
    pj.upper_rad[i] = uj->limits->upper;
    pj.velocity_radps[i] = uj->limits->velocity;
    if (!(pj.lower_rad[i] < pj.upper_rad[i]) || !(pj.velocity_radps[i] > 0))
      throw ConfigError(urdf_path.string(), "joint " + name + ".limit", "empty range or speed");
  }

  static const char* kSlotNames[kLegSlots] = {"hip_yaw", "hip_roll",    "hip_pitch",
                                              "knee",    "ankle_pitch", "ankle_roll"};
  for (int leg = 0; leg < 2; ++leg) {
    for (int s = 0; s < kLegSlots; ++s) {
      const std::string name = std::string(leg == kLegLeft ? "l_" : "r_") + kSlotNames[s];
      pj.leg[leg][s] = pj.index(name);
      if (pj.leg[leg][s] < 0) throw ConfigError(path, "joints", "no joint named " + name);
    }
  }
  pj.waist_yaw = pj.index("waist_yaw");

  for (int i = 0; i < pj.nq; ++i) {
    const std::string& n = pj.names[i];
    std::string other = n;
    if (n.rfind("l_", 0) == 0) other[0] = 'r';
    if (n.rfind("r_", 0) == 0) other[0] = 'l';
    const int m = pj.index(other);
    if (m < 0) throw ConfigError(path, "joints", n + " has no mirrored joint " + other);
    pj.mirror[i] = m;
    pj.mirror_sign[i] = (ends_with(n, "_roll") || ends_with(n, "_yaw")) ? -1.0 : 1.0;
  }

  root.map("poses").map("standing").each([&](const std::string& name, const yaml::Fields& v) {
    const int i = pj.index(name);
    if (i < 0) v.fail("", "no such joint");
    pj.standing_rad[i] = v.value<double>();
  });
  for (int i = 0; i < pj.nq; ++i) {
    if (pj.standing_rad[i] < pj.lower_rad[i] || pj.standing_rad[i] > pj.upper_rad[i])
      throw ConfigError(path, "poses.standing." + pj.names[i], "outside the joint limits");
  }
  return pj;
}

}  // namespace poise::policy
