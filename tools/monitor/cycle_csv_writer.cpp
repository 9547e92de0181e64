#include "tools/monitor/cycle_csv_writer.hpp"

#include <cstdio>

#include "ipc/telemetry/telemetry_names.hpp"
#include "rt/config_error.hpp"

namespace poise {
namespace {

constexpr int slot(TopicId id) { return static_cast<int>(id); }  // per-cycle ids are 0..5

void put(std::string& line, double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), ",%.17g", v);
  line += buf;
}
void put(std::string& line, long long v) {
  line += ',';
  line += std::to_string(v);
}
void put(std::string& line, unsigned long long v) {
  line += ',';
  line += std::to_string(v);
}
void put(std::string& line, const char* name) {
  line += ',';
  line += name;
}
void empty(std::string& line, int n) { line.append(static_cast<std::size_t>(n), ','); }

}  // namespace

CycleCsvWriter::CycleCsvWriter(const std::string& file, const std::vector<TopicId>& topics)
    : out_(file) {
  if (!out_) throw ConfigError("command line", "--csv", "cannot write " + file);
  for (TopicId id : topics) {
    if (topic_kind(id) == TopicKind::kPerCycle && !topic_is_ros(id)) want_[slot(id)] = true;
  }
  std::string h = "cycle,t_ns";
  if (want(TopicId::kCurrents)) {
    h += ",board_seq,current_flags,n_channels";
    for (int i = 0; i < 16; ++i) h += ",counts" + std::to_string(i);
    for (int i = 0; i < 16; ++i) h += ",i" + std::to_string(i) + "_A";
  }
  if (want(TopicId::kCommands)) {
    h += ",n_joints";
    for (int j = 0; j < 24; ++j) h += ",q_cmd" + std::to_string(j) + "_rad";
  }
  if (want(TopicId::kImu)) {
    h += ",imu_flags,gyro_x_radps,gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_y_mps2,"
         "accel_z_mps2,q_WB_w,q_WB_x,q_WB_y,q_WB_z";
  }
  if (want(TopicId::kEstimates)) {
    h += ",estimate_flags,estimator_flags,joint_valid_mask,saturated_mask";
    for (int j = 0; j < 24; ++j) h += ",tau_ext" + std::to_string(j) + "_Nm";
    h += ",sagittal_Nm,sagittal_rate_Nmps,coronal_Nm,coronal_rate_Nmps,sagittal_counts,"
         "coronal_counts,sagittal_counts_dif,coronal_counts_dif,tilt_pitch_rad,tilt_roll_rad,"
         "pitch_rate_radps,roll_rate_radps,accel_fwd_mps2,accel_left_mps2,load_share_left,"
         "push_Nm";
  }
  if (want(TopicId::kState)) {
    h += ",policy_state,policy_transition,policy_reason,region,direction,magnitude,push_active,"
         "push_height,pose_progress,safe_mode_reasons";
  }
  if (want(TopicId::kTiming)) {
    h += ",wake_latency_ns,compute_ns,loop_period_ns,overruns,ring_drops,event_drops";
  }
  out_ << h << "\n";
}

CycleCsvWriter::~CycleCsvWriter() { flush(); }

bool CycleCsvWriter::want(TopicId id) const { return want_[slot(id)]; }

CycleCsvWriter::Row& CycleCsvWriter::row(uint64_t cycle, int64_t t_ns) {
  if (cycle > newest_) newest_ = cycle;
  Row& r = pending_[cycle];
  r.t_ns = t_ns;
  return r;
}

// A sample for a cycle already written (it came later than the join window) is dropped
// rather than written out of order.
#define POISE_CSV_ADD(Type, member, id)                                   \
  void CycleCsvWriter::add(const Type& s) {                               \
    if (!want(id) || (have_written_ && s.cycle <= last_written_)) return; \
    Row& r = row(s.cycle, s.t_ns);                                        \
    r.member = s;                                                         \
    r.has[slot(id)] = true;                                               \
  }
POISE_CSV_ADD(poise_telemetry_Currents, currents, TopicId::kCurrents)
POISE_CSV_ADD(poise_telemetry_Commands, commands, TopicId::kCommands)
POISE_CSV_ADD(poise_telemetry_Imu, imu, TopicId::kImu)
POISE_CSV_ADD(poise_telemetry_Estimates, estimates, TopicId::kEstimates)
POISE_CSV_ADD(poise_telemetry_State, state, TopicId::kState)
POISE_CSV_ADD(poise_telemetry_Timing, timing, TopicId::kTiming)
#undef POISE_CSV_ADD

void CycleCsvWriter::write_ready() {
  while (!pending_.empty() && pending_.begin()->first + kJoinWindow < newest_) {
    write_row(pending_.begin()->first, pending_.begin()->second);
    pending_.erase(pending_.begin());
  }
  out_.flush();
}

void CycleCsvWriter::flush() {
  for (const auto& [cycle, r] : pending_) write_row(cycle, r);
  pending_.clear();
  out_.flush();
}

void CycleCsvWriter::write_row(uint64_t cycle, const Row& r) {
  std::string line = std::to_string(cycle) + "," + std::to_string(r.t_ns);
  if (want(TopicId::kCurrents)) {
    const auto& s = r.currents;
    if (r.has[slot(TopicId::kCurrents)]) {
      put(line, static_cast<unsigned long long>(s.board_seq));
      put(line, static_cast<unsigned long long>(s.flags));
      put(line, static_cast<unsigned long long>(s.n_channels));
      for (int i = 0; i < 16; ++i) put(line, static_cast<unsigned long long>(s.counts[i]));
      for (int i = 0; i < 16; ++i) put(line, s.i_A[i]);
    } else {
      empty(line, 3 + 32);
    }
  }
  if (want(TopicId::kCommands)) {
    if (r.has[slot(TopicId::kCommands)]) {
      put(line, static_cast<unsigned long long>(r.commands.n_joints));
      for (int j = 0; j < 24; ++j) put(line, r.commands.q_cmd_rad[j]);
    } else {
      empty(line, 25);
    }
  }
  if (want(TopicId::kImu)) {
    const auto& s = r.imu;
    if (r.has[slot(TopicId::kImu)]) {
      put(line, static_cast<unsigned long long>(s.flags));
      for (double v : s.gyro_radps) put(line, v);
      for (double v : s.accel_mps2) put(line, v);
      for (double v : s.q_WB_wxyz) put(line, v);
    } else {
      empty(line, 11);
    }
  }
  if (want(TopicId::kEstimates)) {
    const auto& s = r.estimates;
    if (r.has[slot(TopicId::kEstimates)]) {
      put(line, static_cast<unsigned long long>(s.flags));
      put(line, static_cast<unsigned long long>(s.estimator_flags));
      put(line, static_cast<unsigned long long>(s.joint_valid_mask));
      put(line, static_cast<unsigned long long>(s.saturated_mask));
      for (double v : s.tau_ext_Nm) put(line, v);
      for (double v : {s.sagittal_Nm, s.sagittal_rate_Nmps, s.coronal_Nm, s.coronal_rate_Nmps,
                       s.sagittal_counts, s.coronal_counts, s.sagittal_counts_dif,
                       s.coronal_counts_dif, s.tilt_pitch_rad, s.tilt_roll_rad, s.pitch_rate_radps,
                       s.roll_rate_radps, s.accel_fwd_mps2, s.accel_left_mps2, s.load_share_left,
                       s.push_Nm}) {
        put(line, v);
      }
    } else {
      empty(line, 4 + 24 + 16);
    }
  }
  if (want(TopicId::kState)) {
    const auto& s = r.state;
    if (r.has[slot(TopicId::kState)]) {
      namespace tn = telemetry_names;
      put(line, tn::policy_state(s.policy_state));
      put(line, static_cast<unsigned long long>(s.policy_transition ? 1 : 0));
      put(line, tn::reason(s.policy_reason));
      put(line, tn::region(s.region));
      put(line, tn::direction(s.sagittal_dir, s.coronal_dir));
      put(line, tn::magnitude(s.magnitude));
      put(line, static_cast<unsigned long long>(s.push_active ? 1 : 0));
      put(line, tn::push_height(s.push_height));
      put(line, s.pose_progress);
      put(line, static_cast<unsigned long long>(s.safe_mode_reasons));
    } else {
      empty(line, 10);
    }
  }
  if (want(TopicId::kTiming)) {
    const auto& s = r.timing;
    if (r.has[slot(TopicId::kTiming)]) {
      put(line, static_cast<long long>(s.wake_latency_ns));
      put(line, static_cast<long long>(s.compute_ns));
      put(line, static_cast<long long>(s.loop_period_ns));
      put(line, static_cast<unsigned long long>(s.overruns));
      put(line, static_cast<unsigned long long>(s.ring_drops));
      put(line, static_cast<unsigned long long>(s.event_drops));
    } else {
      empty(line, 6);
    }
  }
  out_ << line << "\n";
  ++rows_written_;
  have_written_ = true;
  last_written_ = cycle;
}

}  // namespace poise
