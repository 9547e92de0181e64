#include "drivers/sim/sim_robot.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "drivers/sim/sim_mjcf.hpp"
#include "drivers/sim/supply_current.hpp"
#include "rt/config_error.hpp"

namespace poise::sim {
namespace {

constexpr double kPi = 3.141592653589793;

std::string direction_name(double from_deg) {
  const double a = std::fmod(std::fmod(from_deg, 360.0) + 360.0, 360.0);
  if (a == 0.0) return "front";
  if (a == 90.0) return "left";
  if (a == 180.0) return "back";
  if (a == 270.0) return "right";
  std::array<char, 32> b{};
  std::snprintf(b.data(), b.size(), "%gdeg", a);
  return b.data();
}

}  // namespace

void MjModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }
void MjDataDeleter::operator()(mjData_* d) const { mj_deleteData(d); }

int sensor_adr(const mjModel_* m, const char* name, const std::string& file) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, name);
  if (id < 0) {
    throw ConfigError(file, "(model)", std::string("the MuJoCo model has no sensor ") + name);
  }
  return m->sensor_adr[id];
}

SimRobot::SimRobot(const SimConfig& cfg) : cfg_(cfg) {
  SimMjcf built = build_sim_model(cfg_);
  m_.reset(built.model);
  mjcf_ = std::move(built.xml);
  d_.reset(mj_makeData(m_.get()));
  if (!d_) throw ConfigError(cfg_.file, "(model)", "MuJoCo cannot allocate its data");
  const mjModel* m = m_.get();
  const RobotYaml& r = cfg_.robot;
  for (const RobotJointYaml& jy : r.joints) {
    const int jid = mj_name2id(m, mjOBJ_JOINT, jy.name.c_str());
    if (jid < 0 || m->jnt_type[jid] != mjJNT_HINGE) {
      throw ConfigError(r.file, "joints", jy.name + " is not a revolute joint of the URDF");
    }
    Joint j;
    j.qpos_adr = m->jnt_qposadr[jid];
    j.dof_adr = m->jnt_dofadr[jid];
    j.sign = jy.pulse.sign;
    j.offset_rad = jy.pulse.offset_rad;
    j.map = jy.pulse;
    j.current = cfg_.current;
    joints_.push_back(j);
  }
  // As built: each sensed servo's own K and idle draw, each amplifier's offset, the IMU
  // board's mounting (the description's nominal values where the sim config says nothing).
  const SimAsBuilt& ab = cfg_.as_built;
  for (size_t k = 0; k < r.channel_joint.size(); ++k) {
    Channel ch{r.channel_joint[k], {}, ab.offset_V[k]};
    SupplyCurrentParams& sc = joints_[static_cast<size_t>(ch.joint)].current;
    if (ab.torque_constant_Nm_per_A[k] > 0.0) sc.torque_constant_Nm_per_A = ab.torque_constant_Nm_per_A[k];
    if (ab.has_idle(static_cast<int>(k))) sc.idle_A = ab.idle_A[k];
    channels_.push_back(ch);
  }
  // A servo mounted the other way round turns its shaft against the description's sign.
  for (int jn : ab.reversed_joints) joints_[static_cast<size_t>(jn)].sign = -joints_[static_cast<size_t>(jn)].sign;
  {
    mjtNum q_IS[4], R_IS[9];
    const double hr = 0.5 * ab.imu_mount_rpy_rad[0], hp = 0.5 * ab.imu_mount_rpy_rad[1],
                 hy = 0.5 * ab.imu_mount_rpy_rad[2];
    // Rz(yaw) Ry(pitch) Rx(roll) as a quaternion (w, x, y, z).
    q_IS[0] = std::cos(hr) * std::cos(hp) * std::cos(hy) + std::sin(hr) * std::sin(hp) * std::sin(hy);
    q_IS[1] = std::sin(hr) * std::cos(hp) * std::cos(hy) - std::cos(hr) * std::sin(hp) * std::sin(hy);
    q_IS[2] = std::cos(hr) * std::sin(hp) * std::cos(hy) + std::sin(hr) * std::cos(hp) * std::sin(hy);
    q_IS[3] = std::cos(hr) * std::cos(hp) * std::sin(hy) - std::sin(hr) * std::sin(hp) * std::cos(hy);
    mju_quat2Mat(R_IS, q_IS);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) R_SI_[static_cast<size_t>(3 * a + b)] = R_IS[3 * b + a];
  }
  gyro_adr_ = sensor_adr(m, kImuGyro, cfg_.file);
  accel_adr_ = sensor_adr(m, kImuAccel, cfg_.file);
  root_body_ = mj_name2id(m, mjOBJ_BODY, r.root_link.c_str());
  if (root_body_ < 0) {
    throw ConfigError(r.file, "root_link", r.root_link + " is not a body of the MuJoCo model");
  }
  step_ns_ = static_cast<int64_t>(std::llround(cfg_.physics.timestep_s * 1e9));
  pushes_.reserve(64);
  log_.reserve(64);

  // The settle does not depend on the seed (IMU errors and PWM phases are drawn afterwards),
  // so reset(seed) from the settled snapshot is the same robot as a fresh one with that seed.
  SimRng unseeded(0);
  imu_.init(ImuParams{}, unseeded);
  place_standing();
  const int settle_steps =
      static_cast<int>(std::llround(cfg_.settle_s * 1e9 / static_cast<double>(step_ns_)));
  for (int i = 0; i < settle_steps && !fault_.active; ++i) step_physics();
  if (fault_.active) {
    throw ConfigError(
        cfg_.file, "(model)",
        std::string("the robot does not stand still while settling: ") + fault_.where.data());
  }
  sim_ns_ = 0;
  truth_ = SimGroundTruth{};
  update_truth();
  truth_.max_tilt_deg = truth_.tilt_deg;
  standing_height_m_ = truth_.root_height_m;

  snapshot_d_.reset(mj_makeData(m));
  if (!snapshot_d_) throw ConfigError(cfg_.file, "(model)", "MuJoCo cannot allocate its data");
  mj_copyData(snapshot_d_.get(), m, d_.get());
  snapshot_joints_ = joints_;
  snapshot_channels_ = channels_;
  snapshot_truth_ = truth_;
  snapshot_warn_ = warn_seen_;
  apply_seed(cfg_.seed);
}

void SimRobot::apply_seed(uint64_t seed) {
  cfg_.seed = seed;
  rng_.reseed(seed);
  // Each servo's PWM runs on its own clock: spread the channels' phases.
  const double period_s = 1.0 / cfg_.chain.pwm_hz;
  for (Channel& c : channels_) c.chain.pwm_phase_s = rng_.uniform() * period_s;
  imu_.init(cfg_.imu, rng_);
  // The chips' filters start from what the standing robot reads (its pose was forwarded, so
  // sensordata is valid): unprimed, the frames before the first step would read 0 g, which an
  // estimator takes for a robot lying at a random angle.
  imu_.advance(imu_sensor_axes(gyro_adr_), imu_sensor_axes(accel_adr_), 0.0);
}

void SimRobot::reset(uint64_t seed) {
  mj_copyData(d_.get(), m_.get(), snapshot_d_.get());
  joints_ = snapshot_joints_;
  channels_ = snapshot_channels_;
  truth_ = snapshot_truth_;
  warn_seen_ = snapshot_warn_;
  pushes_.clear();
  log_.clear();
  fault_ = SimFault{};
  sim_ns_ = 0;
  t0_ns_ = 0;
  have_t0_ = false;
  slip_ns_ = 0;
  seq_ = 0;
  pulse_stats_ = SimPulseStats{};
  servo_power_ = true;
  stand_ = Stand{};
  apply_seed(seed);
}

std::array<double, 3> SimRobot::imu_sensor_axes(int adr) const {
  const mjtNum* v = d_->sensordata + adr;
  const std::array<double, 9>& R = R_SI_;
  return {R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
          R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
}

void SimRobot::set_servo_power(bool on) { servo_power_ = on; }

void SimRobot::hold_in_stand(bool hold, const std::array<double, 3>& rpy_rad, double height_m) {
  stand_.active = hold;
  if (!hold) return;
  const int root_q = m_->jnt_qposadr[mj_name2id(m_.get(), mjOBJ_JOINT, kRootJoint)];
  const int root_v = m_->jnt_dofadr[mj_name2id(m_.get(), mjOBJ_JOINT, kRootJoint)];
  const double hr = 0.5 * rpy_rad[0], hp = 0.5 * rpy_rad[1], hy = 0.5 * rpy_rad[2];
  stand_.q_WP = {std::cos(hr) * std::cos(hp) * std::cos(hy) + std::sin(hr) * std::sin(hp) * std::sin(hy),
                 std::sin(hr) * std::cos(hp) * std::cos(hy) - std::cos(hr) * std::sin(hp) * std::sin(hy),
                 std::cos(hr) * std::sin(hp) * std::cos(hy) + std::sin(hr) * std::cos(hp) * std::sin(hy),
                 std::cos(hr) * std::cos(hp) * std::sin(hy) - std::sin(hr) * std::sin(hp) * std::cos(hy)};
  stand_.p_W = {d_->qpos[root_q], d_->qpos[root_q + 1], height_m};
  // Lifted into the stand at rest: the pelvis placed, every body still.
  for (int i = 0; i < 3; ++i) d_->qpos[root_q + i] = stand_.p_W[static_cast<size_t>(i)];
  for (int i = 0; i < 4; ++i) d_->qpos[root_q + 3 + i] = stand_.q_WP[static_cast<size_t>(i)];
  for (int v = 0; v < m_->nv; ++v) d_->qvel[v] = 0.0;
  (void)root_v;
  mj_forward(m_.get(), d_.get());
}

void SimRobot::apply_stand() {
  const int jid = mj_name2id(m_.get(), mjOBJ_JOINT, kRootJoint);
  const int qa = m_->jnt_qposadr[jid], va = m_->jnt_dofadr[jid];
  mjtNum* f = d_->qfrc_applied + va;
  if (!stand_.active) {
    for (int k = 0; k < 6; ++k) f[k] = 0.0;
    return;
  }
  // A stiff, damped spring on the pelvis (free joint: linear dofs in the world frame, angular
  // ones in the pelvis frame), plus the robot's weight carried at its centre of mass.
  constexpr double kp_N_m = 2e4, kd_Ns_m = 600.0, kr_Nm_rad = 2000.0, kdr_Nms_rad = 5.0;
  double M = 0.0;
  for (int b = 1; b < m_->nbody; ++b) M += m_->body_mass[b];
  const double W = M * -m_->opt.gravity[2];
  const mjtNum* p = d_->qpos + qa;
  const mjtNum* v = d_->qvel + va;
  for (int i = 0; i < 3; ++i) f[i] = -kp_N_m * (p[i] - stand_.p_W[static_cast<size_t>(i)]) - kd_Ns_m * v[i];
  f[2] += W;
  // The weight's moment about the pelvis origin, in the pelvis frame.
  const mjtNum* c = d_->subtree_com + 3 * root_body_;
  const double tw[3] = {(c[1] - p[1]) * W, -(c[0] - p[0]) * W, 0.0};
  const mjtNum* R = d_->xmat + 9 * root_body_;
  mjtNum q_err[4], q0_inv[4], q0[4] = {stand_.q_WP[0], stand_.q_WP[1], stand_.q_WP[2], stand_.q_WP[3]};
  mju_negQuat(q0_inv, q0);
  mju_mulQuat(q_err, q0_inv, d_->qpos + qa + 3);
  const double s = q_err[0] < 0 ? -2.0 : 2.0;
  for (int i = 0; i < 3; ++i) {
    const double t_local = R[i] * tw[0] + R[3 + i] * tw[1] + R[6 + i] * tw[2];
    f[3 + i] = -kr_Nm_rad * s * q_err[1 + i] - kdr_Nms_rad * v[3 + i] + t_local;
  }
}

SimRobot::~SimRobot() = default;

void SimRobot::place_standing() {
  mjModel* m = m_.get();
  mjData* d = d_.get();
  mj_resetData(m, d);
  const RobotYaml& r = cfg_.robot;
  for (size_t i = 0; i < joints_.size(); ++i) {
    Joint& j = joints_[i];
    const double q = r.standing_q_rad[i];
    d->qpos[j.qpos_adr] = q;
    j.pulse_us = servo_pulse_us(j.map, q, static_cast<int>(j.map.neutral_us)).us;
  }
  // Root: level, at the origin, lowered until the lowest sole corner touches the floor.
  const int root_q = m_->jnt_qposadr[mj_name2id(m_.get(), mjOBJ_JOINT, kRootJoint)];
  d_->qpos[root_q + 0] = 0.0;
  d_->qpos[root_q + 1] = 0.0;
  d_->qpos[root_q + 2] = 0.0;
  d_->qpos[root_q + 3] = 1.0;
  d_->qpos[root_q + 4] = d_->qpos[root_q + 5] = d_->qpos[root_q + 6] = 0.0;
  mj_kinematics(m_.get(), d_.get());
  double lowest = 1e9;
  for (int g = 0; g < m_->ngeom; ++g) {
    if (m_->geom_bodyid[g] == 0 || m_->geom_type[g] != mjGEOM_BOX) continue;
    const mjtNum* R = d_->geom_xmat + 9 * g;
    const mjtNum* s = m_->geom_size + 3 * g;
    const double half_z = std::abs(R[6]) * s[0] + std::abs(R[7]) * s[1] + std::abs(R[8]) * s[2];
    lowest = std::min(lowest, d_->geom_xpos[3 * g + 2] - half_z);
  }
  d_->qpos[root_q + 2] = -lowest;
  mj_forward(m_.get(), d_.get());
}

void SimRobot::schedule_push(const PushSpec& spec) {
  if (spec.region < 1 || spec.region > kPushRegions || !cfg_.regions[spec.region - 1].defined) {
    throw ConfigError("command line", "--push",
                      "'" + spec.text + "': region " + push_region_name(spec.region) +
                          " is not defined in " + cfg_.file);
  }
  const PushRegionDef& def = cfg_.regions[spec.region - 1];
  Push p;
  p.from_deg = spec.has_from ? spec.from_deg : def.default_from_deg;
  const double a = p.from_deg * kPi / 180.0;
  // A sided region lands on the side the push comes from (left for a purely sagittal one).
  const bool right = def.sided && std::sin(a) < -1e-9;
  const std::string& body = right ? def.body_right : def.body_left;
  p.body = mj_name2id(m_.get(), mjOBJ_BODY, body.c_str());
  p.site = mj_name2id(m_.get(), mjOBJ_SITE, push_site_name(spec.region, right).c_str());
  double dur_s = cfg_.push_duration_s;
  switch (spec.kind) {
    case PushMagnitude::kPreset: {
      const PushPreset& pr = spec.preset == "soft" ? cfg_.soft : cfg_.medium;
      p.torque_spec = true;
      p.peak = def.sagittal ? pr.sagittal_Nm : pr.coronal_Nm;
      dur_s = pr.duration_s;
      break;
    }
    case PushMagnitude::kTorqueNm:
      p.torque_spec = true;
      p.peak = spec.value;
      break;
    case PushMagnitude::kForceN:
      p.torque_spec = false;
      p.peak = spec.value;
      break;
  }
  if (spec.duration_s > 0.0) dur_s = spec.duration_s;
  p.shape = spec.has_shape ? spec.shape : cfg_.push_shape;
  p.offset_B = spec.offset_B;
  p.start_ns = static_cast<int64_t>(std::llround(spec.t_s * 1e9));
  p.dur_ns = std::max<int64_t>(step_ns_, static_cast<int64_t>(std::llround(dur_s * 1e9)));

  PushRecord rec;
  rec.spec = spec.text;
  rec.region = push_region_name(spec.region);
  rec.direction = direction_name(p.from_deg);
  rec.body = body;
  rec.t_s = spec.t_s;
  rec.from_deg = p.from_deg;
  rec.duration_s = static_cast<double>(p.dur_ns) * 1e-9;
  rec.shape = p.shape;
  rec.offset_B = p.offset_B;
  p.record = static_cast<int>(log_.size());
  log_.push_back(rec);
  pushes_.push_back(p);
}

void SimRobot::apply_pushes() {
  for (Push& p : pushes_) {
    if (p.done || sim_ns_ < p.start_ns) continue;
    mjtNum* f = d_->xfrc_applied + 6 * p.body;
    if (sim_ns_ >= p.start_ns + p.dur_ns) {
      p.done = true;
      for (int k = 0; k < 6; ++k) f[k] = 0.0;
      continue;
    }
    // The push point: the region's site moved by the spec's offset (in the body's frame).
    const mjtNum* s_W = d_->site_xpos + 3 * p.site;
    const mjtNum* R_B = d_->xmat + 9 * p.body;
    double p_W[3];
    for (int i = 0; i < 3; ++i)
      p_W[i] = s_W[i] + R_B[3 * i] * p.offset_B[0] + R_B[3 * i + 1] * p.offset_B[1] +
               R_B[3 * i + 2] * p.offset_B[2];
    if (!p.started) {
      // Direction and size are fixed when the push starts: from the robot's heading then, and
      // the point's height over the floor (the lever about the feet for a horizontal force).
      p.started = true;
      const mjtNum* R = d_->xmat + 9 * root_body_;
      const double heading = std::atan2(R[3], R[0]);
      const double a = p.from_deg * kPi / 180.0 + heading;
      p.dir_W = {-std::cos(a), -std::sin(a), 0.0};
      const double h = std::max(1e-3, static_cast<double>(p_W[2]));
      p.force_N = p.torque_spec ? p.peak / h : p.peak;
      PushRecord& rec = log_[p.record];
      rec.applied = true;
      rec.height_m = h;
      rec.force_N = p.force_N;
      rec.magnitude_Nm = p.force_N * h;
    }
    const double u = static_cast<double>(sim_ns_ - p.start_ns) / static_cast<double>(p.dur_ns);
    const double s = p.shape == PushShape::kRect ? 1.0 : std::sin(kPi * u);
    const double F[3] = {p.force_N * s * p.dir_W[0], p.force_N * s * p.dir_W[1], 0.0};
    // xfrc_applied acts at the body's centre of mass: move the force to the push point.
    const mjtNum* c_W = d_->xipos + 3 * p.body;
    const double r[3] = {p_W[0] - c_W[0], p_W[1] - c_W[1], p_W[2] - c_W[2]};
    f[0] = F[0];
    f[1] = F[1];
    f[2] = F[2];
    f[3] = r[1] * F[2] - r[2] * F[1];
    f[4] = r[2] * F[0] - r[0] * F[2];
    f[5] = r[0] * F[1] - r[1] * F[0];
  }
}

void SimRobot::step_physics() {
  const int n_sub = cfg_.physics.servo_substeps;
  const double dt_sub = cfg_.physics.timestep_s / n_sub;
  for (Joint& j : joints_) j.i_accum_A = 0.0;
  for (int k = 0; k < n_sub; ++k) {
    apply_pushes();
    apply_stand();
    for (Joint& j : joints_) {
      const double theta = j.sign * (d_->qpos[j.qpos_adr] - j.offset_rad);
      const double theta_dot = j.sign * d_->qvel[j.dof_adr];
      const bool off = j.limp || !servo_power_;
      if (off) j.servo = Rs1270State{};  // no drive, no torque
      const double tau =
          off ? 0.0 : rs1270_step(cfg_.servo, j.servo, j.pulse_us, theta, theta_dot, dt_sub);
      d_->qfrc_applied[j.dof_adr] = j.sign * tau;
      j.tau_joint_Nm = j.sign * j.servo.torque_Nm;
      // A limp servo still draws its idle current; one without supply draws nothing.
      j.i_supply_A = servo_power_ ? supply_current_A(j.current, j.servo.motor_torque_Nm,
                                                     j.servo.motor_speed_radps)
                                  : 0.0;
      j.i_accum_A += j.i_supply_A;
    }
    mj_step(m_.get(), d_.get());
    check_fault();
    if (fault_.active) return;
  }
  for (Channel& c : channels_) {
    const double i_A = joints_[c.joint].i_accum_A / n_sub;
    if (cfg_.chain.adc_oversample > 1)  // a streaming board: one frame per physics step
      c.chain.frame_counts = sensing_chain_frame(cfg_.chain, c.chain, i_A,
                                                 cfg_.physics.timestep_s, c.offset_V, rng_);
    else
      sensing_chain_advance(cfg_.chain, c.chain, i_A, cfg_.physics.timestep_s);
  }
  imu_.advance(imu_sensor_axes(gyro_adr_), imu_sensor_axes(accel_adr_), cfg_.physics.timestep_s);
  sim_ns_ += step_ns_;
  update_truth();
}

void SimRobot::set_fault(const char* what, int dof, double value) {
  fault_.active = true;
  fault_.t_s = static_cast<double>(sim_ns_) * 1e-9;
  const char* jname = "?";
  const char* part = "";
  if (dof >= 0 && dof < m_->nv) {
    const int jnt = m_->dof_jntid[dof];
    const char* n = mj_id2name(m_.get(), mjOBJ_JOINT, jnt);
    if (n) jname = n;
    if (m_->jnt_type[jnt] == mjJNT_FREE) {
      static constexpr const char* kParts[6] = {" (base vx)", " (base vy)", " (base vz)",
                                                " (base wx)", " (base wy)", " (base wz)"};
      part = kParts[std::clamp(dof - m_->jnt_dofadr[jnt], 0, 5)];
    }
  }
  std::snprintf(fault_.where.data(), fault_.where.size(), "%s of %s%s = %.3g", what, jname, part,
                value);
}

void SimRobot::check_fault() {
  // MuJoCo resets the data itself on a bad qpos/qvel/qacc: its warning counters say so.
  static constexpr int kWarn[3] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
  static constexpr const char* kWhat[3] = {"MuJoCo: bad qpos", "MuJoCo: bad qvel",
                                           "MuJoCo: bad qacc"};
  for (int i = 0; i < 3; ++i) {
    const int n = d_->warning[kWarn[i]].number;
    if (n != warn_seen_[i]) {
      warn_seen_[i] = n;
      set_fault(kWhat[i], d_->warning[kWarn[i]].lastinfo, std::nan(""));
      return;
    }
  }
  // The worst offender names the place: a blow-up spreads to every dof within a few steps.
  int worst = -1;
  double worst_abs = cfg_.unstable_speed;
  for (int v = 0; v < m_->nv; ++v) {
    const double qd = d_->qvel[v];
    if (!std::isfinite(qd)) {
      set_fault("qvel", v, qd);
      return;
    }
    if (std::abs(qd) > worst_abs) {
      worst_abs = std::abs(qd);
      worst = v;
    }
  }
  if (worst >= 0) set_fault("qvel", worst, d_->qvel[worst]);
}

void SimRobot::update_truth() {
  const mjtNum* R = d_->xmat + 9 * root_body_;
  const double cos_tilt = std::clamp(static_cast<double>(R[8]), -1.0, 1.0);
  truth_.t_s = static_cast<double>(sim_ns_) * 1e-9;
  truth_.tilt_deg = std::acos(cos_tilt) * 180.0 / kPi;
  truth_.root_height_m = d_->xpos[3 * root_body_ + 2];
  truth_.max_tilt_deg = std::max(truth_.max_tilt_deg, truth_.tilt_deg);
  if (!truth_.fallen && standing_height_m_ > 0.0 &&
      (truth_.tilt_deg > cfg_.fall_tilt_deg ||
       truth_.root_height_m < cfg_.fall_height_frac * standing_height_m_)) {
    truth_.fallen = true;
    truth_.fallen_t_s = truth_.t_s;
  }
}

void SimRobot::read(int64_t t_ns, SensorFrame& out) {
  if (!have_t0_) {
    have_t0_ = true;
    t0_ns_ = t_ns;
  }
  int64_t target = t_ns - t0_ns_;
  if (cfg_.mode == SimMode::kRealTime) {
    const int64_t max_ns = static_cast<int64_t>(std::llround(cfg_.realtime_max_catchup_s * 1e9));
    if (target - sim_ns_ > max_ns) {
      const int64_t lost = target - sim_ns_ - max_ns;
      slip_ns_ += lost;
      t0_ns_ += lost;
      target -= lost;
    }
  }
  while (!fault_.active && sim_ns_ + step_ns_ <= target) step_physics();

  const uint32_t flags = fault_.active ? kSampleCorrupt : 0u;
  CurrentCounts& c = out.current;
  c.t_rx_ns = t_ns;
  c.seq = seq_++;
  c.n_channels = static_cast<uint16_t>(channels_.size());
  for (size_t k = 0; k < channels_.size(); ++k) {
    c.counts[k] =
        cfg_.chain.adc_oversample > 1
            ? static_cast<uint16_t>(std::min<uint32_t>(channels_[k].chain.frame_counts, UINT16_MAX))
            : adc_counts(cfg_.chain, channels_[k].chain.v_filter_V + channels_[k].offset_V,
                         cfg_.chain.adc_noise_V * rng_.gaussian());
  }
  c.flags = flags;

  ImuReading& imu = out.imu;
  imu.t_rx_ns = t_ns;
  imu_.sample(rng_, imu.gyro_radps, imu.accel_mps2);
  imu.flags = flags;

  JointFeedback& jf = out.joints;
  jf.t_rx_ns = t_ns;
  jf.n_joints = static_cast<uint16_t>(joints_.size());
  for (size_t i = 0; i < joints_.size(); ++i) {
    jf.q_rad[i] = d_->qpos[joints_[i].qpos_adr];
    jf.current_A[i] = joints_[i].tau_joint_Nm / joints_[i].current.torque_constant_Nm_per_A;
  }
  jf.flags = flags;
}

void SimRobot::set_servo_limp(int joint, bool limp) {
  if (joint >= 0 && joint < static_cast<int>(joints_.size())) joints_[joint].limp = limp;
}

void SimRobot::write(int64_t /*t_ns*/, const JointCommand& cmd) {
  const size_t n = std::min<size_t>(cmd.n_joints, joints_.size());
  for (size_t i = 0; i < n; ++i) {
    Joint& j = joints_[i];
    const ServoPulse p = servo_pulse_us(j.map, cmd.q_rad[i], static_cast<int>(j.pulse_us));
    pulse_stats_.clamped += p.clamped ? 1 : 0;
    pulse_stats_.held += p.held ? 1 : 0;
    j.pulse_us = p.us;
  }
}

}  // namespace poise::sim
