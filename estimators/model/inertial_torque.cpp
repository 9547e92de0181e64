#include "estimators/model/inertial_torque.hpp"

#include <cassert>
#include <utility>

namespace poise::model {
namespace {

// The angular velocity that turns R0 into R1 in dt (world/foot frame): R1·R0ᵀ ≈ I + [ω dt]×.
Eigen::Vector3d angular_velocity(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R0,
                                 double dt_s) {
  const Eigen::Matrix3d D = R1 * R0.transpose();
  return Eigen::Vector3d(D(2, 1) - D(1, 2), D(0, 2) - D(2, 0), D(1, 0) - D(0, 1)) /
         (2.0 * dt_s);
}

}  // namespace

void load_torque(const RobotModel& model, const RobotData& data,
                 std::span<const Eigen::Vector3d> F_P, std::span<const Eigen::Vector3d> N_P,
                 std::span<Eigen::Vector3d> sum_F, std::span<Eigen::Vector3d> sum_M,
                 std::span<double> tau_Nm) {
  const size_t n = model.links.size();
  assert(F_P.size() >= n && N_P.size() >= n && sum_F.size() >= n && sum_M.size() >= n);
  for (size_t i = 0; i < n; ++i) {
    const Link& l = model.links[i];
    const Eigen::Vector3d c = data.X_PL[i] * l.com_L;
    sum_F[i] = F_P[i];
    sum_M[i] = c.cross(F_P[i]) + N_P[i];  // about P's origin
  }
  // Preorder: a reverse sweep accumulates each subtree.
  for (size_t i = n - 1; i > 0; --i) {
    const auto parent = static_cast<size_t>(model.links[i].parent);
    sum_F[parent] += sum_F[i];
    sum_M[parent] += sum_M[i];
  }
  // The feet carry the total in the gravity split's shares.
  const double wL = data.load_share[kLeft], wR = data.load_share[kRight];
  const Eigen::Vector3d r =
      sum_M[0] - (wL * data.p_P_sole[kLeft] + wR * data.p_P_sole[kRight]).cross(sum_F[0]);
  const std::array<Eigen::Vector3d, 2> f{-wL * sum_F[0], -wR * sum_F[0]};
  const std::array<Eigen::Vector3d, 2> nk{-wL * r, -wR * r};
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& J = model.joints[j];
    const auto li = static_cast<size_t>(J.link);
    const Pose& X = data.X_PL[li];
    const Eigen::Vector3d a_P = X.R * model.links[li].axis_J;
    Eigen::Vector3d m = sum_M[li] - X.p.cross(sum_F[li]);
    if (J.leg >= 0) {
      const auto k = static_cast<size_t>(J.leg);
      m += (data.p_P_sole[k] - X.p).cross(f[k]) + nk[k];
    }
    tau_Nm[j] = -a_P.dot(m);
  }
}

void InertialTorque::init(const RobotModel& model) {
  const size_t n = model.links.size();
  for (auto& foot : hist_)
    for (Sample& s : foot) {
      s.c.assign(n, Eigen::Vector3d::Zero());
      s.R.assign(n, Eigen::Matrix3d::Identity());
    }
  for (auto& w : omega_prev_) w.assign(n, Eigen::Vector3d::Zero());
  F_P_.assign(n, Eigen::Vector3d::Zero());
  N_P_.assign(n, Eigen::Vector3d::Zero());
  sum_F_.assign(n, Eigen::Vector3d::Zero());
  sum_M_.assign(n, Eigen::Vector3d::Zero());
  tau_.assign(static_cast<size_t>(model.nq()), 0.0);
  n_ = 0;
}

void InertialTorque::reset() { n_ = 0; }

void InertialTorque::step(const RobotModel& model, const RobotData& data, double dt_s,
                          std::span<double> tau_Nm) {
  const size_t n = model.links.size();
  // Shift the history (swap the buffers, no copies) and store this pose in each foot's frame.
  for (int k = 0; k < 2; ++k) {
    std::swap(hist_[k][2], hist_[k][1]);
    std::swap(hist_[k][1], hist_[k][0]);
    const Pose X_FP = data.X_PL[static_cast<size_t>(model.legs[k].foot)].inverse();
    Sample& s = hist_[k][0];
    for (size_t i = 0; i < n; ++i) {
      const Pose& X = data.X_PL[i];
      s.c[i] = X_FP * (X * model.links[i].com_L);
      s.R[i] = X_FP.R * X.R;
    }
  }
  if (n_ < 3) ++n_;
  if (n_ < 3 || dt_s <= 0.0) {
    // Angular velocity for the next sample's derivative.
    if (n_ >= 2 && dt_s > 0.0)
      for (int k = 0; k < 2; ++k)
        for (size_t i = 0; i < n; ++i)
          omega_prev_[k][i] = angular_velocity(hist_[k][0].R[i], hist_[k][1].R[i], dt_s);
    return;
  }
  const double inv_dt2 = 1.0 / (dt_s * dt_s);
  const double wL = data.load_share[kLeft], wR = data.load_share[kRight];
  for (size_t i = 0; i < n; ++i) {
    const Link& l = model.links[i];
    Eigen::Vector3d a_P = Eigen::Vector3d::Zero(), w_P = Eigen::Vector3d::Zero(),
                    dw_P = Eigen::Vector3d::Zero();
    for (int k = 0; k < 2; ++k) {
      const double w = k == kLeft ? wL : wR;
      const Eigen::Matrix3d& R_PF = data.X_PL[static_cast<size_t>(model.legs[k].foot)].R;
      const Sample &s0 = hist_[k][0], &s1 = hist_[k][1], &s2 = hist_[k][2];
      const Eigen::Vector3d a_F = (s0.c[i] - 2.0 * s1.c[i] + s2.c[i]) * inv_dt2;
      const Eigen::Vector3d w_F = angular_velocity(s0.R[i], s1.R[i], dt_s);
      const Eigen::Vector3d dw_F = (w_F - omega_prev_[k][i]) / dt_s;
      omega_prev_[k][i] = w_F;
      a_P += w * (R_PF * a_F);
      w_P += w * (R_PF * w_F);
      dw_P += w * (R_PF * dw_F);
    }
    const Eigen::Matrix3d& R_PL = data.X_PL[i].R;
    const Eigen::Matrix3d I_P = R_PL * l.inertia_L * R_PL.transpose();
    F_P_[i] = -l.mass_kg * a_P;
    N_P_[i] = -(I_P * dw_P + w_P.cross(I_P * w_P));
  }
  load_torque(model, data, F_P_, N_P_, sum_F_, sum_M_, tau_);
  for (size_t j = 0; j < tau_.size() && j < tau_Nm.size(); ++j) tau_Nm[j] += tau_[j];
}

}  // namespace poise::model
