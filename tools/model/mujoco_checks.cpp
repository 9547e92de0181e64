#include "tools/model/mujoco_checks.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/model/gravity.hpp"
#include "estimators/model/inertial_torque.hpp"
#include "estimators/model/kinematics.hpp"
#include "estimators/model/mjcf_export.hpp"
#include "tools/model/model_checks.hpp"

namespace poise::model {
namespace {

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

MjModelPtr load_file(const std::string& path) {
  std::array<char, 1000> err{};
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err.data(), static_cast<int>(err.size()));
  if (!m) throw std::runtime_error("MuJoCo cannot load " + path + ": " + err.data());
  return MjModelPtr(m);
}

// An MJCF string through MuJoCo's virtual file system (no temporary file).
MjModelPtr load_string(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo VFS: cannot make file");
  }
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  std::array<char, 1000> err{};
  mjModel* m = mj_loadXML(name, vfs.get(), err.data(), static_cast<int>(err.size()));
  mj_deleteVFS(vfs.get());
  if (!m)
    throw std::runtime_error(std::string("MuJoCo cannot load the exported MJCF: ") + err.data());
  return MjModelPtr(m);
}

// qpos address of each of the model's joints in the MuJoCo model.
std::vector<int> qpos_map(const RobotModel& model, const mjModel* m) {
  std::vector<int> adr;
  for (const Joint& j : model.joints) {
    const int id = mj_name2id(m, mjOBJ_JOINT, j.name.c_str());
    if (id < 0) throw std::runtime_error("MuJoCo model has no joint " + j.name);
    adr.push_back(m->jnt_qposadr[id]);
  }
  return adr;
}

std::vector<int> dof_map(const RobotModel& model, const mjModel* m) {
  std::vector<int> adr;
  for (const Joint& j : model.joints) {
    adr.push_back(m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, j.name.c_str())]);
  }
  return adr;
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng, double max_angle_rad) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, max_angle_rad);
  const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  return Eigen::AngleAxisd(u(rng), axis).toRotationMatrix();
}

}  // namespace

FkVsMujoco fk_vs_mujoco(const RobotModel& model, int n_poses, uint64_t seed) {
  const MjModelPtr m = load_file(model.urdf_path);
  const MjDataPtr d(mj_makeData(m.get()));
  const std::vector<int> qadr = qpos_map(model, m.get());
  std::vector<int> body(model.links.size());
  for (size_t i = 0; i < model.links.size(); ++i) {
    body[i] = mj_name2id(m.get(), mjOBJ_BODY, model.links[i].name.c_str());
    if (body[i] < 0) throw std::runtime_error("MuJoCo model has no body " + model.links[i].name);
  }
  RobotData data = make_robot_data(model);
  std::mt19937_64 rng(seed);
  FkVsMujoco r;
  for (int k = 0; k < n_poses; ++k) {
    const std::vector<double> q = random_pose(model, rng, 0.0, 0.0);
    for (size_t j = 0; j < q.size(); ++j) d->qpos[qadr[j]] = q[j];
    mj_kinematics(m.get(), d.get());
    forward_kinematics(model, data, q);
    for (size_t i = 0; i < model.links.size(); ++i) {
      const mjtNum* xp = d->xpos + 3 * body[i];
      const mjtNum* xm = d->xmat + 9 * body[i];
      const Pose& X = data.X_PL[i];
      for (int a = 0; a < 3; ++a) {
        r.max_pos_err_m = std::max(r.max_pos_err_m, std::abs(X.p[a] - xp[a]));
        for (int b = 0; b < 3; ++b) {
          r.max_rot_err = std::max(r.max_rot_err, std::abs(X.R(a, b) - xm[3 * a + b]));
        }
      }
      ++r.bodies_compared;
    }
  }
  return r;
}

GravityVsMujoco gravity_vs_mujoco(const RobotModel& model, int n_poses, uint64_t seed,
                                  double max_tilt_rad) {
  GravityVsMujoco r;
  std::array<MjModelPtr, 2> m;
  std::array<MjDataPtr, 2> d;
  std::array<std::vector<int>, 2> qadr, vadr;
  for (int s : {kLeft, kRight}) {
    const auto su = static_cast<size_t>(s);
    m[su] = load_string(to_mjcf(model, model.legs[su].foot));
    d[su].reset(mj_makeData(m[su].get()));
    qadr[su] = qpos_map(model, m[su].get());
    vadr[su] = dof_map(model, m[su].get());
  }
  RobotData data = make_robot_data(model);
  std::vector<double> tau(static_cast<size_t>(model.nq())), tau2(tau.size());
  std::vector<mjtNum> jacp, jacr;
  std::mt19937_64 rng(seed);
  for (int k = 0; k < n_poses; ++k) {
    const std::vector<double> q = random_pose(model, rng, 0.0, 0.0);
    const Eigen::Matrix3d R_WP = random_rotation(rng, max_tilt_rad);
    // Double support by the COM split, in the pelvis frame.
    gravity_torque(model, data, q, R_WP, Support::kDoubleByCom, tau2);
    const RobotData split = data;
    for (int s : {kLeft, kRight}) {
      const auto su = static_cast<size_t>(s);
      const auto other = static_cast<size_t>(1 - s);
      gravity_torque(model, data, q, R_WP, s == kLeft ? Support::kLeftFoot : Support::kRightFoot,
                     tau);
      // The MuJoCo model stands on this foot at the world origin with identity orientation, so
      // its world frame is the foot frame F: g_F = R_PF^T R_WP^T g_W.
      const Pose X_PF = data.X_PL[static_cast<size_t>(model.legs[su].foot)];
      const Pose X_FP = X_PF.inverse();
      const Eigen::Vector3d g_F =
          (R_WP * X_PF.R).transpose() * Eigen::Vector3d(0, 0, -kGravity_m_s2);
      mjModel* mm = m[su].get();
      mjData* dd = d[su].get();
      for (int a = 0; a < 3; ++a) mm->opt.gravity[a] = g_F[a];
      mju_zero(dd->qvel, mm->nv);
      mju_zero(dd->qacc, mm->nv);
      for (size_t j = 0; j < q.size(); ++j) dd->qpos[qadr[su][j]] = q[j];
      mj_inverse(mm, dd);
      for (size_t j = 0; j < q.size(); ++j) {
        const double e = std::abs(tau[j] - dd->qfrc_inverse[vadr[su][j]]);
        r.max_err_single_Nm = std::max(r.max_err_single_Nm, e);
        r.max_abs_tau_Nm = std::max(r.max_abs_tau_Nm, std::abs(tau[j]));
      }
      // Double support: the other foot's reaction as an external wrench at its sole centre.
      // The actuators supply qfrc_inverse minus what that wrench supplies, J^T [f; n].
      const int other_body = mj_name2id(mm, mjOBJ_BODY, model.legs[other].foot_link.c_str());
      const Eigen::Vector3d s_F = X_FP * split.p_P_sole[other];
      const Eigen::Vector3d f_F = X_FP.R * split.f_P_ground[other];
      const Eigen::Vector3d n_F = X_FP.R * split.n_P_ground[other];
      jacp.assign(static_cast<size_t>(3 * mm->nv), 0.0);
      jacr.assign(static_cast<size_t>(3 * mm->nv), 0.0);
      mj_kinematics(mm, dd);
      mj_comPos(mm, dd);
      const mjtNum point[3] = {s_F.x(), s_F.y(), s_F.z()};
      mj_jac(mm, dd, jacp.data(), jacr.data(), point, other_body);
      for (size_t j = 0; j < q.size(); ++j) {
        const auto v = static_cast<size_t>(vadr[su][j]);
        const auto nv = static_cast<size_t>(mm->nv);
        double ext = 0.0;
        for (size_t a = 0; a < 3; ++a) {
          ext += jacp[a * nv + v] * f_F[static_cast<Eigen::Index>(a)] +
                 jacr[a * nv + v] * n_F[static_cast<Eigen::Index>(a)];
        }
        const double e = std::abs(tau2[j] - (dd->qfrc_inverse[v] - ext));
        r.max_err_double_Nm = std::max(r.max_err_double_Nm, e);
      }
    }
    ++r.poses;
  }
  r.max_err_Nm = std::max(r.max_err_single_Nm, r.max_err_double_Nm);
  return r;
}

InertialVsMujoco inertial_vs_mujoco(const RobotModel& model, int n_samples, uint64_t seed,
                                    double dt_s) {
  InertialVsMujoco r;
  RobotData data = make_robot_data(model);
  const auto nq = static_cast<size_t>(model.nq());
  std::vector<double> q(nq), tau(nq);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> amp(-0.3, 0.3), freq(2.0, 12.0), phase(0.0, 6.3);
  for (int s : {kLeft, kRight}) {
    const auto su = static_cast<size_t>(s);
    const MjModelPtr mm = load_string(to_mjcf(model, model.legs[su].foot));
    const MjDataPtr dd(mj_makeData(mm.get()));
    const std::vector<int> qadr = qpos_map(model, mm.get()), vadr = dof_map(model, mm.get());
    for (int a = 0; a < 3; ++a) mm->opt.gravity[a] = 0.0;
    for (int k = 0; k < n_samples; ++k) {
      // q_j(t) = q0_j + A_j sin(w_j t + phi_j): pose, speed and acceleration in closed form.
      const std::vector<double> q0 = random_pose(model, rng, 0.0, 0.0);
      std::vector<double> A(nq), w(nq), ph(nq);
      for (size_t j = 0; j < nq; ++j) A[j] = amp(rng), w[j] = freq(rng), ph[j] = phase(rng);
      const auto at = [&](double t) {
        for (size_t j = 0; j < nq; ++j) q[j] = q0[j] + A[j] * std::sin(w[j] * t + ph[j]);
      };
      InertialTorque it;
      it.init(model);
      const Support support = s == kLeft ? Support::kLeftFoot : Support::kRightFoot;
      // Three poses, t = 0, h, 2h: the differences are centred on h.
      for (int i = 0; i < 3; ++i) {
        at(i * dt_s);
        gravity_torque(model, data, q, Eigen::Matrix3d::Identity(), support, tau);
        std::fill(tau.begin(), tau.end(), 0.0);
        it.step(model, data, dt_s, tau);
      }
      const double t = dt_s;
      for (size_t j = 0; j < nq; ++j) {
        const double x = w[j] * t + ph[j];
        dd->qpos[qadr[j]] = q0[j] + A[j] * std::sin(x);
        dd->qvel[vadr[j]] = A[j] * w[j] * std::cos(x);
        dd->qacc[vadr[j]] = -A[j] * w[j] * w[j] * std::sin(x);
      }
      mj_inverse(mm.get(), dd.get());
      for (size_t j = 0; j < nq; ++j) {
        r.max_err_Nm = std::max(r.max_err_Nm, std::abs(tau[j] - dd->qfrc_inverse[vadr[j]]));
        r.max_abs_tau_Nm = std::max(r.max_abs_tau_Nm, std::abs(dd->qfrc_inverse[vadr[j]]));
      }
      ++r.samples;
    }
  }
  return r;
}

}  // namespace poise::model
