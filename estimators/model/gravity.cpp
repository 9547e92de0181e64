#include "estimators/model/gravity.hpp"

#include <algorithm>
#include <cassert>

#include "estimators/model/kinematics.hpp"

namespace poise::model {

void center_of_mass(const RobotModel& model, RobotData& data) {
  const size_t n = model.links.size();
  for (size_t i = 0; i < n; ++i) {
    const Link& l = model.links[i];
    data.mc_subtree_P[i] = l.mass_kg * (data.X_PL[i] * l.com_L);
  }
  // Preorder: children come after their parent, so a reverse sweep accumulates subtrees.
  for (size_t i = n - 1; i > 0; --i) {
    data.mc_subtree_P[static_cast<size_t>(model.links[i].parent)] += data.mc_subtree_P[i];
  }
  data.p_P_com = data.mc_subtree_P[0] / model.mass_kg;
}

namespace {

// The share of the weight on the right foot by the lever rule (unclamped).
double lever_rule_right(const RobotData& data, const Eigen::Matrix3d& R_WP) {
  // Project on the plane normal to gravity: remove the world-vertical component, which in P is
  // the third row of R_WP.
  const Eigen::Vector3d up_P = R_WP.row(2).transpose();
  auto horizontal = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    return v - v.dot(up_P) * up_P;
  };
  const Eigen::Vector3d span = horizontal(data.p_P_sole[kRight] - data.p_P_sole[kLeft]);
  const double span2 = span.squaredNorm();
  if (span2 < 1e-12) return 0.5;  // feet one above the other: no lever, split evenly
  return horizontal(data.p_P_com - data.p_P_sole[kLeft]).dot(span) / span2;
}

}  // namespace

void support_split(const RobotModel& model, RobotData& data, const Eigen::Matrix3d& R_WP,
                   Support support) {
  for (size_t s = 0; s < 2; ++s) {
    const Leg& L = model.legs[s];
    data.p_P_sole[s] = data.X_PL[static_cast<size_t>(L.foot)] * L.p_F_sole;
  }
  data.split_clamped = false;
  double w_right = 0.5;
  switch (support) {
    case Support::kLeftFoot:
      w_right = 0.0;
      break;
    case Support::kRightFoot:
      w_right = 1.0;
      break;
    case Support::kDoubleEqual:
      w_right = 0.5;
      break;
    case Support::kDoubleByCom: {
      const double t = lever_rule_right(data, R_WP);
      w_right = std::clamp(t, 0.0, 1.0);
      data.split_clamped = (w_right != t);
      break;
    }
    case Support::kNone:
      // The stand carries the weight at the pelvis: no ground reaction on either foot.
      data.load_share = {0.0, 0.0};
      for (size_t s = 0; s < 2; ++s) {
        data.f_P_ground[s].setZero();
        data.n_P_ground[s].setZero();
      }
      return;
  }
  data.load_share = {1.0 - w_right, w_right};
  const Eigen::Vector3d Mg_P = model.mass_kg * kGravity_m_s2 * -R_WP.row(2).transpose();
  const Eigen::Vector3d r = (data.p_P_com - data.load_share[kLeft] * data.p_P_sole[kLeft] -
                             data.load_share[kRight] * data.p_P_sole[kRight])
                                .cross(Mg_P);
  for (size_t s = 0; s < 2; ++s) {
    data.f_P_ground[s] = -data.load_share[s] * Mg_P;
    data.n_P_ground[s] = -data.load_share[s] * r;
  }
}

void gravity_torque(const RobotModel& model, RobotData& data, std::span<const double> q_rad,
                    const Eigen::Matrix3d& R_WP, Support support, std::span<double> tau_Nm) {
  assert(tau_Nm.size() == static_cast<size_t>(model.nq()));
  forward_kinematics(model, data, q_rad);
  center_of_mass(model, data);
  support_split(model, data, R_WP, support);
  const Eigen::Vector3d g_P = -kGravity_m_s2 * R_WP.row(2).transpose();
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& J = model.joints[j];
    const Link& l = model.links[static_cast<size_t>(J.link)];
    const Pose& X = data.X_PL[static_cast<size_t>(J.link)];
    const Eigen::Vector3d a_P = X.R * l.axis_J;
    const Eigen::Vector3d& p = X.p;
    // Moment about p_j of everything acting on the URDF child subtree: gravity, and the ground
    // reaction if this joint's leg stands.
    Eigen::Vector3d m =
        (data.mc_subtree_P[static_cast<size_t>(J.link)] - l.subtree_mass_kg * p).cross(g_P);
    if (J.leg >= 0) {
      const auto k = static_cast<size_t>(J.leg);
      m += (data.p_P_sole[k] - p).cross(data.f_P_ground[k]) + data.n_P_ground[k];
    }
    tau_Nm[j] = -a_P.dot(m);
  }
}

}  // namespace poise::model
