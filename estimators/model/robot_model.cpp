#include "estimators/model/robot_model.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>

#include "drivers/io/sensor_frame.hpp"
#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::model {
namespace {

constexpr double kGeomTol = 1e-12;

std::string fmt_vec(const Eigen::Vector3d& v) {
  return "(" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) +
         ")";
}

// urdfdom reports its parse errors through console_bridge; keep them for the ConfigError.
class CapturingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

Pose to_pose(const urdf::Pose& u) {
  Pose X;
  const Eigen::Quaterniond q(u.rotation.w, u.rotation.x, u.rotation.y, u.rotation.z);
  X.R = q.toRotationMatrix();
  // Keep identity exact for the common rpy="0 0 0" (toRotationMatrix already is, but a
  // non-normalised quaternion from the parser must not leak rounding in).
  if (u.rotation.x == 0.0 && u.rotation.y == 0.0 && u.rotation.z == 0.0) X.R.setIdentity();
  X.p << u.position.x, u.position.y, u.position.z;
  return X;
}

// Vertical extent (min, max z in the root frame) of one geometry at a link pose.
void extend_height(const urdf::Geometry& g, const Pose& X_PG, double& zmin, double& zmax) {
  std::vector<Eigen::Vector3d> corners;
  if (g.type == urdf::Geometry::BOX) {
    const auto& b = static_cast<const urdf::Box&>(g);
    for (int i = 0; i < 8; ++i) {
      corners.emplace_back((i & 1 ? 0.5 : -0.5) * b.dim.x, (i & 2 ? 0.5 : -0.5) * b.dim.y,
                           (i & 4 ? 0.5 : -0.5) * b.dim.z);
    }
  } else if (g.type == urdf::Geometry::CYLINDER) {
    const auto& c = static_cast<const urdf::Cylinder&>(g);
    for (int i = 0; i < 8; ++i) {
      corners.emplace_back((i & 1 ? 1 : -1) * c.radius, (i & 2 ? 1 : -1) * c.radius,
                           (i & 4 ? 0.5 : -0.5) * c.length);
    }
  } else if (g.type == urdf::Geometry::SPHERE) {
    const auto& s = static_cast<const urdf::Sphere&>(g);
    // A sphere's extent is the same along any rotated axis.
    zmin = std::min(zmin, X_PG.p.z() - s.radius);
    zmax = std::max(zmax, X_PG.p.z() + s.radius);
    return;
  } else {
    return;  // meshes: no extent known without loading them
  }
  for (const auto& c : corners) {
    const double z = (X_PG * c).z();
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
  }
}

bool near(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).cwiseAbs().maxCoeff() <= kGeomTol;
}

}  // namespace

const char* leg_joint_name(int leg_joint) {
  static constexpr std::array<const char*, kLegJoints> kNames = {
      "hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"};
  return leg_joint >= 0 && leg_joint < kLegJoints ? kNames[static_cast<size_t>(leg_joint)] : "?";
}

ServoPulseMap RobotModel::servo_map(int j) const {
  const Joint& J = joints[static_cast<size_t>(j)];
  ServoPulseMap s;
  s.neutral_us = servo.neutral_us;
  s.us_per_rad = servo.us_per_rad;
  s.min_us = servo.min_us;
  s.max_us = servo.max_us;
  s.sign = J.sign;
  s.offset_rad = J.offset_rad;
  return s;
}

int RobotModel::joint_index(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::joint_index_by_short_name(std::string_view short_name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].short_name == short_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::link_index(std::string_view name) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const std::vector<double>& RobotModel::pose(const std::string& name) const {
  const auto it = poses.find(name);
  if (it == poses.end()) throw ConfigError(yaml_path, "poses." + name, "no such pose");
  return it->second;
}

RobotModel load_robot_model(const std::string& yaml_path) {
  namespace fs = std::filesystem;
  RobotModel m;
  m.yaml_path = yaml_path;

  // ---- YAML ----
  const yaml::Fields root = yaml::Fields::load(yaml_path);
  if (!root.node().IsMap()) root.fail("document", "must be a mapping");
  root.known({"robot", "urdf", "root_link", "imu_link", "feet", "servo", "joints", "held_servos",
              "current_sense", "poses", "calibration"});
  m.robot_name = root.get<std::string>("robot", "");
  const auto urdf_rel = root.get<std::string>("urdf");
  const fs::path urdf_path = fs::path(urdf_rel).is_absolute()
                                 ? fs::path(urdf_rel)
                                 : fs::path(yaml_path).parent_path() / urdf_rel;
  m.urdf_path = urdf_path.string();
  if (!fs::is_regular_file(urdf_path)) {
    throw ConfigError(yaml_path, "urdf", "file not found: " + m.urdf_path);
  }

  // ---- URDF ----
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr u;
  {
    std::ifstream in(urdf_path);
    const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    u = urdf::parseURDF(xml);
  }
  console_bridge::restorePreviousOutputHandler();
  const std::string& uf = m.urdf_path;
  if (!u) {
    throw ConfigError(uf, "robot",
                      handler.messages.empty() ? "not a valid URDF" : handler.messages);
  }
  const urdf::LinkConstSharedPtr root_link = u->getRoot();
  if (!root_link) throw ConfigError(uf, "robot", "no root link");
  if (root.has("root_link")) {
    const auto want = root.get<std::string>("root_link");
    if (root_link->name != want) {
      throw ConfigError(uf, "link " + root_link->name,
                        "is the URDF's root, but " + yaml_path + " says root_link: " + want);
    }
  }

  // Links in depth-first preorder, so every subtree is a contiguous range.
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{root_link, -1}};
  std::vector<Pose> X_P_zero;  // link poses at the zero pose, for the structure checks
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  std::vector<std::string> movable;  // URDF movable joints in tree order
  while (!stack.empty()) {
    auto [ul, parent] = stack.back();
    stack.pop_back();
    Link l;
    l.name = ul->name;
    l.parent = parent;
    if (!ul->inertial) {
      throw ConfigError(uf, "link " + l.name + " inertial", "missing (every link needs a mass)");
    }
    l.mass_kg = ul->inertial->mass;
    if (!(l.mass_kg > 0.0)) throw ConfigError(uf, "link " + l.name + " mass", "must be > 0");
    const Pose X_LI = to_pose(ul->inertial->origin);
    l.com_L = X_LI.p;
    Eigen::Matrix3d I;
    I << ul->inertial->ixx, ul->inertial->ixy, ul->inertial->ixz, ul->inertial->ixy,
        ul->inertial->iyy, ul->inertial->iyz, ul->inertial->ixz, ul->inertial->iyz,
        ul->inertial->izz;
    l.inertia_L = X_LI.R * I * X_LI.R.transpose();
    Pose X_P;
    if (const auto& uj = ul->parent_joint) {
      l.joint_name = uj->name;
      l.X_parent_joint = to_pose(uj->parent_to_joint_origin_transform);
      if (uj->type == urdf::Joint::REVOLUTE || uj->type == urdf::Joint::CONTINUOUS) {
        Eigen::Vector3d a(uj->axis.x, uj->axis.y, uj->axis.z);
        if (a.norm() < 0.5) throw ConfigError(uf, "joint " + uj->name + " axis", "zero axis");
        l.axis_J = a.normalized();
        movable.push_back(uj->name);
      } else if (uj->type != urdf::Joint::FIXED) {
        throw ConfigError(uf, "joint " + uj->name + " type",
                          "only revolute, continuous and fixed joints are supported");
      }
      X_P = X_P_zero[static_cast<size_t>(parent)] * l.X_parent_joint;
    }
    for (const auto& vis : ul->visual_array) {
      if (vis && vis->geometry)
        extend_height(*vis->geometry, X_P * to_pose(vis->origin), zmin, zmax);
    }
    for (const auto& col : ul->collision_array) {
      if (col && col->geometry)
        extend_height(*col->geometry, X_P * to_pose(col->origin), zmin, zmax);
    }
    X_P_zero.push_back(X_P);
    const int me = static_cast<int>(m.links.size());
    m.links.push_back(std::move(l));
    // Push children in reverse so that they come out in URDF order.
    for (auto it = ul->child_links.rbegin(); it != ul->child_links.rend(); ++it) {
      stack.emplace_back(*it, me);
    }
  }
  const int nlinks = static_cast<int>(m.links.size());
  for (Link& l : m.links) {
    l.origin_is_translation =
        (l.X_parent_joint.R.array() == Eigen::Matrix3d::Identity().array()).all();
    for (int k = 0; k < 3; ++k) {
      if (std::abs(l.axis_J[k]) == 1.0) {
        l.axis_k = k;
        l.axis_sign = l.axis_J[k];
      }
    }
  }
  for (int i = nlinks - 1; i >= 0; --i) {
    Link& l = m.links[static_cast<size_t>(i)];
    l.subtree_mass_kg += l.mass_kg;
    if (l.subtree_end == 0) l.subtree_end = i + 1;
    if (l.parent >= 0) {
      Link& p = m.links[static_cast<size_t>(l.parent)];
      p.subtree_mass_kg += l.subtree_mass_kg;
      p.subtree_end = std::max(p.subtree_end, l.subtree_end);
    }
  }
  m.mass_kg = m.links[0].subtree_mass_kg;
  m.height_m = zmax > zmin ? zmax - zmin : 0.0;

  // ---- joints (YAML order) ----
  const yaml::Fields jn = root.list("joints", 1);
  if (jn.size() > static_cast<size_t>(kMaxJoints)) {
    jn.fail("", "at most " + std::to_string(kMaxJoints) + " joints");
  }
  std::set<std::string> seen, seen_short;
  for (size_t k = 0; k < jn.size(); ++k) {
    Joint j;
    j.name = jn[k].get<std::string>("name");
    const std::string wj = "joints." + j.name;
    const yaml::Fields jf(jn[k].node(), yaml_path, wj);  // named by the joint from here on
    jf.known({"name", "short", "servo_channel", "sign", "offset_rad"});
    const urdf::JointConstSharedPtr uj = u->getJoint(j.name);
    if (!uj) throw ConfigError(yaml_path, wj, "unknown joint: not in " + uf);
    if (uj->type == urdf::Joint::FIXED) {
      throw ConfigError(yaml_path, wj, "is a fixed joint in " + uf);
    }
    if (!seen.insert(j.name).second) throw ConfigError(yaml_path, wj, "listed twice");
    j.short_name = jf.get<std::string>("short");
    if (!seen_short.insert(j.short_name).second) {
      throw ConfigError(yaml_path, wj + ".short", "short name " + j.short_name + " used twice");
    }
    j.servo_channel = jf.get<int>("servo_channel");
    if (j.servo_channel < 0 || j.servo_channel > 31) {
      throw ConfigError(yaml_path, wj + ".servo_channel", "must be 0..31 (SSC-32)");
    }
    j.sign = jf.get<int>("sign");
    if (j.sign != 1 && j.sign != -1) throw ConfigError(yaml_path, wj + ".sign", "must be 1 or -1");
    j.offset_rad = jf.number("offset_rad", -std::numbers::pi, std::numbers::pi);
    j.link = m.link_index(uj->child_link_name);
    if (uj->limits) {
      j.lower_rad = j.urdf_lower_rad = uj->limits->lower;
      j.upper_rad = j.urdf_upper_rad = uj->limits->upper;
      j.effort_Nm = uj->limits->effort;
      j.velocity_rad_s = uj->limits->velocity;
    }
    if (uj->type == urdf::Joint::CONTINUOUS || !(j.upper_rad > j.lower_rad)) {
      throw ConfigError(uf, "joint " + j.name + " limit",
                        "needs lower < upper (servo joints have a finite travel)");
    }
    m.links[static_cast<size_t>(j.link)].q = static_cast<int>(m.joints.size());
    m.joints.push_back(std::move(j));
  }
  for (const auto& name : movable) {
    if (!seen.count(name)) {
      throw ConfigError(
          yaml_path, "joints",
          "required joint " + name + " (a movable joint in " + uf + ") is not listed");
    }
  }

  // ---- legs ----
  const yaml::Fields feet = root.map("feet");
  feet.known({"left", "right"});
  const std::array<const char*, 2> side = {"left", "right"};
  const std::array<Eigen::Vector3d, 6> kAxis = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                                Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
                                                Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  for (int s = 0; s < 2; ++s) {
    Leg& leg = m.legs[static_cast<size_t>(s)];
    const std::string wf = std::string("feet.") + side[static_cast<size_t>(s)];
    leg.foot_link = feet.get<std::string>(side[static_cast<size_t>(s)]);
    leg.foot = m.link_index(leg.foot_link);
    if (leg.foot < 0) throw ConfigError(yaml_path, wf, "unknown link " + leg.foot_link);
    std::vector<int> chain;  // links from the foot up to (not including) the root
    const std::string wl = "leg to " + leg.foot_link;
    for (int l = leg.foot; l > 0; l = m.links[static_cast<size_t>(l)].parent) {
      if (m.links[static_cast<size_t>(l)].q < 0) {
        throw ConfigError(uf, "joint " + m.links[static_cast<size_t>(l)].joint_name,
                          wl + ": a leg may hold only its 6 revolute joints (this one is fixed)");
      }
      chain.push_back(l);
    }
    if (chain.size() != kLegJoints) {
      throw ConfigError(
          uf, wl, "needs 6 revolute joints from the root, found " + std::to_string(chain.size()));
    }
    if (chain.front() != leg.foot) {
      throw ConfigError(uf, "link " + leg.foot_link, "must be the ankle roll joint's child link");
    }
    std::reverse(chain.begin(), chain.end());
    std::array<AxisLine, 6> axes;
    for (size_t k = 0; k < kLegJoints; ++k) {
      const Link& l = m.links[static_cast<size_t>(chain[k])];
      const Pose& X = X_P_zero[static_cast<size_t>(chain[k])];
      leg.link[k] = chain[k];
      leg.q[k] = l.q;
      m.joints[static_cast<size_t>(l.q)].leg = s;
      m.joints[static_cast<size_t>(l.q)].leg_joint = static_cast<int>(k);
      const std::string wj = "joint " + l.joint_name;
      if (!X.R.isIdentity(kGeomTol)) {
        throw ConfigError(uf, wj, "leg joint frames must be aligned with the root frame at zero");
      }
      if (!near(l.axis_J, kAxis[k])) {
        throw ConfigError(uf, wj + " axis",
                          std::string("the ") + leg_joint_name(static_cast<int>(k)) +
                              " joint must turn about " +
                              fmt_vec(kAxis[k]) + " (closed-form leg IK), got " +
                              fmt_vec(l.axis_J));
      }
      axes[k] = {X.p, X.R * l.axis_J};
    }
    const Eigen::Vector3d& hip = axes[0].point_P;
    if (!near(axes[1].point_P, hip) || !near(axes[2].point_P, hip)) {
      throw ConfigError(uf, "joint " + m.links[static_cast<size_t>(chain[1])].joint_name,
                        "the three hip axes must meet in one point");
    }
    const Eigen::Vector3d thigh = axes[3].point_P - hip, shin = axes[4].point_P - axes[3].point_P;
    if (std::abs(thigh.x()) > kGeomTol || std::abs(thigh.y()) > kGeomTol || thigh.z() >= 0.0 ||
        std::abs(shin.x()) > kGeomTol || std::abs(shin.y()) > kGeomTol || shin.z() >= 0.0) {
      throw ConfigError(uf, "joint " + m.links[static_cast<size_t>(chain[3])].joint_name,
                        "thigh and shin must hang straight down (-z) at the zero pose");
    }
    if (!near(axes[5].point_P, axes[4].point_P)) {
      throw ConfigError(uf, "joint " + m.links[static_cast<size_t>(chain[5])].joint_name,
                        "the ankle pitch and roll axes must meet in one point");
    }
    leg.p_PH = hip;
    leg.thigh_m = -thigh.z();
    leg.shin_m = -shin.z();
    // The sole: bottom face centre of the foot's collision box.
    const urdf::LinkConstSharedPtr uf_link = u->getLink(leg.foot_link);
    bool have_sole = false;
    for (const auto& col : uf_link->collision_array) {
      if (col && col->geometry && col->geometry->type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(*col->geometry);
        const Pose X_FB = to_pose(col->origin);
        leg.p_F_sole = X_FB * Eigen::Vector3d(0, 0, -0.5 * b.dim.z);
        leg.sole_length_m = b.dim.x;  // the box is axis-aligned with the foot frame (TigerBot)
        leg.sole_width_m = b.dim.y;
        have_sole = true;
        break;
      }
    }
    if (!have_sole) {
      throw ConfigError(uf, "link " + leg.foot_link + " collision",
                        "needs a box (the sole, and the simulator's foot contact)");
    }
    leg.dh = derive_dh_table(axes, X_P_zero[static_cast<size_t>(leg.foot)]);
  }

  if (root.has("imu_link")) {
    const auto name = root.get<std::string>("imu_link");
    m.imu_link = m.link_index(name);
    if (m.imu_link < 0) throw ConfigError(yaml_path, "imu_link", "unknown link " + name);
  }

  // ---- servo pulse mapping, and each joint's limits within the servo's reach ----
  const yaml::Fields sv = root.map("servo");
  sv.known({"neutral_us", "us_per_rad", "min_us", "max_us"});
  // Whole microseconds: the SSC-32 takes integer pulses, and the range is compared with them.
  m.servo.min_us = sv.integer("min_us", 1, 100000);
  m.servo.max_us = sv.integer("max_us", 1, 100000);
  if (!(m.servo.min_us < m.servo.max_us)) sv.fail("max_us", "must exceed min_us");
  m.servo.neutral_us = sv.number("neutral_us", m.servo.min_us, m.servo.max_us);
  m.servo.us_per_rad = sv.number("us_per_rad", 1, 1e5);
  std::set<int> servo_channels;
  for (size_t k = 0; k < m.joints.size(); ++k) {
    Joint& j = m.joints[k];
    if (!servo_channels.insert(j.servo_channel).second) {
      throw ConfigError(yaml_path, "joints." + j.name + ".servo_channel",
                        "channel " + std::to_string(j.servo_channel) + " used twice");
    }
    // The angles the pulse range reaches, one at each end (which end depends on the sign).
    const ServoPulseMap map = m.servo_map(static_cast<int>(k));
    const double a = servo_angle_rad(map, m.servo.min_us), b = servo_angle_rad(map, m.servo.max_us);
    j.lower_rad = std::max(j.urdf_lower_rad, std::min(a, b));
    j.upper_rad = std::min(j.urdf_upper_rad, std::max(a, b));
    if (!(j.lower_rad < j.upper_rad)) {
      throw ConfigError(yaml_path, "joints." + j.name + ".offset_rad",
                        "the servo's pulse range reaches " + yaml::fmt(std::min(a, b)) + ".." +
                            yaml::fmt(std::max(a, b)) + " rad, outside the URDF's limits " +
                            yaml::fmt(j.urdf_lower_rad) + ".." + yaml::fmt(j.urdf_upper_rad));
    }
  }

  // ---- held servos ----
  if (root.has("held_servos")) {
    const yaml::Fields held = root.list("held_servos");
    for (size_t k = 0; k < held.size(); ++k) {
      held[k].known({"name", "servo_channel", "pulse_us"});
      HeldServo h;
      h.name = held[k].get<std::string>("name");
      h.servo_channel = held[k].integer("servo_channel", 0, 31);
      h.pulse_us = held[k].integer("pulse_us", static_cast<int>(m.servo.min_us),
                                   static_cast<int>(m.servo.max_us));
      if (!servo_channels.insert(h.servo_channel).second) {
        held[k].fail("servo_channel", "channel " + std::to_string(h.servo_channel) +
                                          " is used twice (by a joint or another held servo)");
      }
      m.held_servos.push_back(std::move(h));
    }
  }

  // ---- current-sense chain and channel map ----
  const yaml::Fields cs = root.map("current_sense");
  cs.known({"adc_bits", "vref_V", "gain_V_per_V", "shunt_ohm", "filter_tau_s",
            "torque_constant_Nm_per_A", "idle_A", "channels"});
  CurrentSenseCalibration& cal = m.current_sense;
  cal.adc_bits = cs.integer("adc_bits", 8, 16);
  cal.vref_V = cs.number("vref_V", 0.5, 50);
  cal.gain_V_per_V = cs.number("gain_V_per_V", 0.1, 1e4);
  cal.shunt_ohm = cs.number("shunt_ohm", 1e-4, 10);
  cal.filter_tau_s = cs.number("filter_tau_s", 0, 10);
  cal.torque_constant_Nm_per_A = cs.number("torque_constant_Nm_per_A", 1e-3, 100);
  cal.idle_A = cs.number("idle_A", 0, 10);
  const yaml::Fields ch = cs.list("channels", 1);
  if (ch.size() > static_cast<size_t>(kMaxCurrentChannels)) {
    ch.fail("", "at most " + std::to_string(kMaxCurrentChannels) + " channels");
  }
  std::set<int> sensed;
  for (size_t k = 0; k < ch.size(); ++k) {
    ch[k].known({"channel", "joint"});
    CurrentChannel c;
    // The board sends the channels in this order; each entry names its place, as a check.
    c.channel = ch[k].integer("channel", 0, kMaxCurrentChannels - 1);
    if (c.channel != static_cast<int>(k)) {
      ch[k].fail("channel", "channels must be listed in order 0, 1, ... (the board's frame order)");
    }
    const auto name = ch[k].get<std::string>("joint");
    c.joint = m.joint_index(name);
    if (c.joint < 0) ch[k].fail("joint", "unknown joint " + name);
    if (!sensed.insert(c.joint).second) ch[k].fail("joint", name + " is sensed twice");
    c.torque_constant_Nm_per_A = cal.torque_constant_Nm_per_A;
    c.idle_A = cal.idle_A;
    m.current_channels.push_back(c);
  }

  // ---- poses ----
  root.map("poses").each([&](const std::string& pname, const yaml::Fields& pose) {
    std::vector<double> q(static_cast<size_t>(m.nq()), 0.0);
    if (!pose.node().IsMap()) pose.fail("", "must be a mapping joint: angle");
    pose.each([&](const std::string& jname, const yaml::Fields& angle) {
      const int j = m.joint_index(jname);
      if (j < 0) angle.fail("", "unknown joint");
      const double v = angle.value<double>();
      const Joint& J = m.joints[static_cast<size_t>(j)];
      if (v < J.lower_rad || v > J.upper_rad) {
        angle.fail("", "outside the joint's limits " + yaml::fmt(J.lower_rad) + ".." +
                           yaml::fmt(J.upper_rad) + " rad (the URDF's within the servo's reach)");
      }
      q[static_cast<size_t>(j)] = v;
    });
    m.poses[pname] = std::move(q);
  });
  if (!m.poses.count("standing")) throw ConfigError(yaml_path, "poses.standing", "missing");

  // ---- the measured calibration, if this robot has one ----
  if (root.has("calibration")) {
    const std::string cal_path = root.file_path("calibration");
    if (!fs::is_regular_file(cal_path)) {
      throw ConfigError(yaml_path, "calibration", "file not found: " + cal_path);
    }
    apply_calibration_file(m, cal_path);
  }
  return m;
}

Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

void apply_calibration_file(RobotModel& m, const std::string& path) {
  const yaml::Fields root = yaml::Fields::load(path);
  if (!root.node().IsMap()) root.fail("document", "must be a mapping");
  root.known({"robot", "current_channels", "imu", "servo_signs_checked"});
  const auto robot = root.get<std::string>("robot");
  if (robot != m.robot_name) {
    root.fail("robot", "is '" + robot + "', but " + m.yaml_path + " describes '" + m.robot_name +
                           "' (a calibration file belongs to one robot)");
  }
  m.calibration_path = path;
  if (root.has("current_channels")) {
    const yaml::Fields ch = root.list("current_channels");
    std::set<int> seen;
    for (size_t k = 0; k < ch.size(); ++k) {
      const yaml::Fields e = ch[k];
      e.known({"channel", "joint", "offset_counts", "noise_counts", "torque_constant_Nm_per_A",
               "idle_A", "fit"});
      const int c = e.integer("channel", 0, static_cast<int>(m.current_channels.size()) - 1);
      if (!seen.insert(c).second) e.fail("channel", "channel " + std::to_string(c) + " listed twice");
      CurrentChannel& cc = m.current_channels[static_cast<size_t>(c)];
      const auto joint = e.get<std::string>("joint");
      const std::string& sensed = m.joints[static_cast<size_t>(cc.joint)].name;
      if (joint != sensed) {
        e.fail("joint", "is " + joint + ", but the description senses " + sensed +
                            " on channel " + std::to_string(c) + " (calibrated for another map?)");
      }
      if (e.has("offset_counts")) {
        cc.offset_counts = e.number("offset_counts", -1000, 1000);
        cc.noise_counts = e.number("noise_counts", 0, 1000, 0.0);
        cc.offset_measured = true;
      }
      if (e.has("torque_constant_Nm_per_A") || e.has("idle_A")) {
        cc.torque_constant_Nm_per_A = e.number("torque_constant_Nm_per_A", 1e-3, 100);
        cc.idle_A = e.number("idle_A", 0, 10);
        cc.torque_fitted = true;
      }
      if (e.has("fit")) {
        // The fit's quality, for people and reports: read so that a typo there is caught too.
        const yaml::Fields f = e.map("fit");
        f.known({"poses", "torque_span_Nm", "rms_residual_A", "k_rel_se", "r_squared"});
        if (f.has("poses")) f.integer("poses", 0, 100000);
        for (const char* key : {"torque_span_Nm", "rms_residual_A", "k_rel_se", "r_squared"})
          if (f.has(key)) f.number(key, -1e9, 1e9);
      }
    }
  }
  if (root.has("imu")) {
    const yaml::Fields imu = root.map("imu");
    imu.known({"mount_rpy_rad", "fit"});
    const yaml::Fields r = imu.at("mount_rpy_rad");
    if (!r.defined() || !r.node().IsSequence() || r.size() != 3) {
      imu.fail("mount_rpy_rad", "must be [roll, pitch, yaw] in rad");
    }
    Eigen::Vector3d rpy;
    for (size_t i = 0; i < 3; ++i) {
      rpy[static_cast<Eigen::Index>(i)] = r[i].value<double>();
      if (!std::isfinite(rpy[static_cast<Eigen::Index>(i)]) ||
          std::abs(rpy[static_cast<Eigen::Index>(i)]) > std::numbers::pi) {
        r[i].fail("", "must be a finite angle within [-pi, pi] rad");
      }
    }
    m.R_IS = rotation_from_rpy(rpy);
    if (imu.has("fit")) {
      const yaml::Fields f = imu.map("fit");
      f.known({"poses", "gravity_residual_mps2"});
      if (f.has("poses")) f.integer("poses", 0, 100000);
      if (f.has("gravity_residual_mps2")) f.number("gravity_residual_mps2", 0, 1e9);
    }
  }
  if (root.has("servo_signs_checked")) {
    const yaml::Fields s = root.list("servo_signs_checked");
    for (size_t k = 0; k < s.size(); ++k) {
      const auto name = s[k].value<std::string>();
      if (m.joint_index(name) < 0) s[k].fail("", "no joint named " + name);
    }
  }
}

}  // namespace poise::model
