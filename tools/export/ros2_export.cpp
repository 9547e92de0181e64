#include "tools/export/ros2_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "estimators/push/tilt_orientation.hpp"
#include "ipc/telemetry/telemetry_names.hpp"
#include "tools/export/cdr_writer.hpp"

namespace poise::mcap {
namespace {

// The definitions as ROS 2 ships them (common_interfaces, rcl_interfaces), comments left out.
const char* const kTime = "int32 sec\nuint32 nanosec\n";
const char* const kHeader = "builtin_interfaces/Time stamp\nstring frame_id\n";
const char* const kSeparator =
    "================================================================================\n";

std::string with_deps(const std::string& main,
                      const std::vector<std::pair<const char*, const char*>>& deps) {
  std::string s = main;
  for (const auto& [name, def] : deps) {
    s += kSeparator;
    s += "MSG: ";
    s += name;
    s += "\n";
    s += def;
  }
  return s;
}

const std::vector<std::pair<const char*, const char*>>& header_deps() {
  static const std::vector<std::pair<const char*, const char*>> d = {
      {"std_msgs/Header", kHeader}, {"builtin_interfaces/Time", kTime}};
  return d;
}

const std::array<Ros2Schema, kRos2TopicCount>& schemas() {
  static const std::array<Ros2Schema, kRos2TopicCount> s = [] {
    const std::string joint_state =
        "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
        "float64[] effort\n";
    auto imu_deps = header_deps();
    imu_deps.insert(imu_deps.begin() + 1,
                    {{"geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"},
                     {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"}});
    return std::array<Ros2Schema, kRos2TopicCount>{{
        {"/poise/joint_states", "sensor_msgs/msg/JointState",
         with_deps(joint_state, header_deps())},
        {"/poise/joint_feedback", "sensor_msgs/msg/JointState",
         with_deps(joint_state, header_deps())},
        {"/poise/imu", "sensor_msgs/msg/Imu",
         with_deps("std_msgs/Header header\ngeometry_msgs/Quaternion orientation\n"
                   "float64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\n"
                   "float64[9] angular_velocity_covariance\n"
                   "geometry_msgs/Vector3 linear_acceleration\n"
                   "float64[9] linear_acceleration_covariance\n",
                   imu_deps)},
        {"/poise/currents", "poise_msgs/msg/Currents",
         with_deps("# The current-sense board's reading: raw counts, supply current, and its\n"
                   "# change over the standing baseline, per channel.\n"
                   "std_msgs/Header header\nuint32 board_seq\nuint32 flags\nstring[] channel\n"
                   "uint16[] counts\nfloat64[] current_a\nfloat64[] delta_current_a\n",
                   header_deps())},
        {"/poise/estimate", "poise_msgs/msg/Estimate",
         with_deps("# poise's estimator (estimators/push/estimate.hpp). N m, N m/s, rad, m/s^2.\n"
                   "std_msgs/Header header\nuint32 flags\n"
                   "float64 sagittal_nm\nfloat64 sagittal_rate_nmps\nfloat64 coronal_nm\n"
                   "float64 coronal_rate_nmps\nfloat64 sagittal_counts\nfloat64 coronal_counts\n"
                   "float64 sagittal_counts_dif\nfloat64 coronal_counts_dif\n"
                   "float64 tilt_pitch_rad\nfloat64 tilt_roll_rad\nfloat64 pitch_rate_radps\n"
                   "float64 roll_rate_radps\nfloat64 accel_fwd_mps2\nfloat64 accel_left_mps2\n"
                   "float64 load_share_left\nstring region\nuint8 region_code\n"
                   "string direction\nint8 sagittal_dir\nint8 coronal_dir\nstring magnitude\n"
                   "float64 push_nm\nbool push_active\nbool push_onset\nstring[] joint\n"
                   "float64[] tau_ext_nm\nfloat64[] tau_gravity_nm\n",
                   header_deps())},
        {"/poise/policy", "poise_msgs/msg/Policy",
         with_deps("# poise's balance policy (policy/balance/policy_output.hpp).\n"
                   "std_msgs/Header header\nstring state\nuint8 state_code\n"
                   "string previous_state\nbool transition\nstring reason\nfloat64 progress\n"
                   "string push_height\nuint32 safe_reasons\n",
                   header_deps())},
        {"/poise/events", "poise_msgs/msg/Event",
         with_deps("# Something that happened (ipc/telemetry/telemetry_event.hpp).\n"
                   "std_msgs/Header header\nstring kind\nstring text\nstring region\n"
                   "string direction\nstring magnitude\nfloat64 magnitude_nm\n"
                   "string from_state\nstring to_state\nstring reason\nuint32 flags\n",
                   header_deps())},
    }};
  }();
  return s;
}

void put_header(CdrWriter& w, int64_t t_ns, const std::string& frame_id) {
  // builtin_interfaces/Time: seconds and nanoseconds, the latter in [0, 1e9).
  const int64_t sec = t_ns >= 0 ? t_ns / 1000000000 : -((-t_ns + 999999999) / 1000000000);
  w.put(static_cast<int32_t>(sec));
  w.put(static_cast<uint32_t>(t_ns - sec * 1000000000));
  w.put_string(frame_id);
}

std::size_t joints(const rt::CycleRecord& r, const Ros2Names& n) {
  return std::min<std::size_t>({r.cmd.n_joints, kMaxJoints, n.joint_names.size()});
}

}  // namespace

const Ros2Schema& ros2_schema(Ros2Topic topic) {
  return schemas()[static_cast<std::size_t>(topic)];
}

std::vector<uint8_t> joint_states_cdr(const rt::CycleRecord& r, const Ros2Names& n) {
  CdrWriter w;
  put_header(w, r.t_ns, "");
  const std::size_t nj = joints(r, n);
  w.put_strings(n.joint_names, nj);
  w.put_sequence(r.cmd.q_rad.data(), nj);
  w.put(uint32_t{0});  // velocity: none
  w.put(uint32_t{0});  // effort: none
  return w.bytes();
}

std::vector<uint8_t> joint_feedback_cdr(const rt::CycleRecord& r, const Ros2Names& n) {
  CdrWriter w;
  put_header(w, r.in.joints.t_rx_ns, "");
  const std::size_t nj = std::min<std::size_t>(r.in.joints.n_joints, n.joint_names.size());
  w.put_strings(n.joint_names, nj);
  w.put_sequence(r.in.joints.q_rad.data(), nj);
  w.put(uint32_t{0});
  w.put_sequence(r.in.joints.current_A.data(), nj);  // effort: the motor current, A
  return w.bytes();
}

std::vector<uint8_t> imu_cdr(const rt::CycleRecord& r, const Ros2Names& n) {
  CdrWriter w;
  put_header(w, r.t_ns, n.imu_frame_id);
  const uint32_t bad = kEstImuMissing | kEstImuStale | kEstImuCorrupt;
  std::array<double, 9> cov{};
  if ((r.est.flags & bad) == 0) {
    const auto q = tilt_quaternion_wxyz(r.est.tilt_pitch_rad, r.est.tilt_roll_rad);
    for (double v : {q[1], q[2], q[3], q[0]}) w.put(v);  // x, y, z, w
  } else {
    for (double v : {0.0, 0.0, 0.0, 1.0}) w.put(v);
    cov[0] = -1.0;  // sensor_msgs/Imu: no orientation estimate
  }
  w.put_array(cov.data(), 9);
  for (double v : r.in.imu.gyro_radps) w.put(v);
  const std::array<double, 9> zero{};
  w.put_array(zero.data(), 9);
  for (double v : r.in.imu.accel_mps2) w.put(v);
  w.put_array(zero.data(), 9);
  return w.bytes();
}

std::vector<uint8_t> currents_cdr(const rt::CycleRecord& r, const Ros2Names& n) {
  CdrWriter w;
  put_header(w, r.t_ns, "");
  w.put(r.in.current.seq);
  w.put(r.in.current.flags);
  const std::size_t nc = std::min<std::size_t>(r.in.current.n_channels, kMaxCurrentChannels);
  std::vector<std::string> names = n.channel_names;
  for (std::size_t c = names.size(); c < nc; ++c) names.push_back("ch" + std::to_string(c));
  w.put_strings(names, nc);
  w.put_sequence(r.in.current.counts.data(), nc);
  w.put_sequence(r.est.current_A.data(), nc);
  w.put_sequence(r.est.delta_current_A.data(), nc);
  return w.bytes();
}

std::vector<uint8_t> estimate_cdr(const rt::CycleRecord& r, const Ros2Names& n) {
  const Estimate& e = r.est;
  CdrWriter w;
  put_header(w, r.t_ns, "");
  w.put(e.flags);
  for (double v : {e.sagittal_Nm, e.sagittal_rate_Nmps, e.coronal_Nm, e.coronal_rate_Nmps,
                   e.sagittal_counts, e.coronal_counts, e.sagittal_counts_dif, e.coronal_counts_dif,
                   e.tilt_pitch_rad, e.tilt_roll_rad, e.pitch_rate_radps, e.roll_rate_radps,
                   e.accel_fwd_mps2, e.accel_left_mps2, e.load_share_left}) {
    w.put(v);
  }
  w.put_string(to_string(e.region));
  w.put(static_cast<uint8_t>(e.region));
  w.put_string(direction_name(e.sagittal_dir, e.coronal_dir));
  w.put(e.sagittal_dir);
  w.put(e.coronal_dir);
  w.put_string(to_string(e.magnitude));
  w.put(e.push_Nm);
  w.put_bool(e.push_active);
  w.put_bool(e.push_onset);
  const std::size_t nj = std::min<std::size_t>({e.n_joints, kMaxJoints, n.joint_names.size()});
  w.put_strings(n.joint_names, nj);
  w.put_sequence(e.tau_ext_Nm.data(), nj);
  w.put_sequence(e.tau_gravity_Nm.data(), nj);
  return w.bytes();
}

std::vector<uint8_t> policy_cdr(const rt::CycleRecord& r) {
  const PolicyOutput& p = r.pol;
  CdrWriter w;
  put_header(w, r.t_ns, "");
  w.put_string(to_string(p.state));
  w.put(static_cast<uint8_t>(p.state));
  w.put_string(to_string(p.prev_state));
  w.put_bool(p.transition);
  w.put_string(p.transition ? to_string(p.reason) : "none");
  w.put(p.progress);
  w.put_string(to_string(p.push_height));
  w.put(r.safe_reasons);
  return w.bytes();
}

std::vector<uint8_t> event_cdr(const TelemetryEvent& e) {
  namespace tn = telemetry_names;
  CdrWriter w;
  put_header(w, e.t_ns, "");
  w.put_string(to_string(e.kind));
  w.put_string(e.text);
  const bool classified = e.kind == TelemetryEventKind::kClassification;
  const bool transition = e.kind == TelemetryEventKind::kPolicyTransition;
  w.put_string(classified ? tn::region(e.region) : "");
  w.put_string(classified ? tn::direction(e.sagittal_dir, e.coronal_dir) : "");
  w.put_string(classified ? tn::magnitude(e.magnitude) : "");
  w.put(e.magnitude_Nm);
  w.put_string(transition ? tn::policy_state(e.from_state) : "");
  w.put_string(transition ? tn::policy_state(e.to_state) : "");
  w.put_string(transition ? tn::reason(e.reason) : "");
  w.put(e.flags);
  return w.bytes();
}

}  // namespace poise::mcap
