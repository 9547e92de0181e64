#include "drivers/faults/faulty_robot.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>

#include "rt/config_error.hpp"

namespace poise::faults {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

// The RT thread stalls: on the robot's clock it really stops; on a virtual clock the stall is
// the loop time the cycle's work took.
void stall(rt::LoopClock* clock, int64_t dur_ns) {
  if (clock != nullptr && clock->is_virtual()) {
    static_cast<rt::VirtualClock*>(clock)->advance(dur_ns);
    return;
  }
  timespec ts{static_cast<time_t>(dur_ns / 1'000'000'000), static_cast<long>(dur_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, &ts) != 0) {
  }
}

}  // namespace

FaultyRobot::FaultyRobot(RobotIo& inner, const std::vector<FaultSpec>& faults,
                         const FaultTiming& timing, uint64_t seed, LimpServos* limp,
                         rt::LoopClock* clock)
    : inner_(inner), specs_(faults), timing_(timing), rng_(seed ^ 0x6661756c74ull),
      limp_(limp), clock_(clock) {
  if (faults.size() > static_cast<std::size_t>(kMaxFaults)) {
    throw ConfigError("command line", "--fault",
                      "at most " + std::to_string(kMaxFaults) + " faults in one run");
  }
  n_ = static_cast<int>(faults.size());
  for (int i = 0; i < n_; ++i) {
    const FaultSpec& f = specs_[static_cast<std::size_t>(i)];
    if (f.kind == FaultKind::kLimp && limp_ == nullptr) {
      throw ConfigError("command line", "--fault", "'" + f.text + "': limp needs the simulator");
    }
    if (f.kind == FaultKind::kNoise && f.target == FaultTarget::kCurrentBoard &&
        !(timing_.current_counts_per_A[0] > 0.0)) {
      throw ConfigError("command line", "--fault",
                        "'" + f.text + "': the current board's counts per ampere are not known");
    }
    start_rel_ns_[i] = to_ns(f.t_s);
    end_rel_ns_[i] = f.dur_s > 0.0 ? start_rel_ns_[i] + std::max<int64_t>(1, to_ns(f.dur_s)) : -1;
  }
}

bool FaultyRobot::active(int i, int64_t rel_ns) const {
  return rel_ns >= start_rel_ns_[i] && (end_rel_ns_[i] < 0 || rel_ns < end_rel_ns_[i]);
}

void FaultyRobot::read(int64_t t_ns, SensorFrame& out) {
  if (!have_t0_) {
    have_t0_ = true;
    t0_ns_ = t_ns;
  }
  const int64_t rel = t_ns - t0_ns_;
  last_rel_ns_ = rel;
  inner_.read(t_ns, out);

  // Starts and ends, then each device's fault this cycle (the last listed wins on one device).
  int cur = -1, imu = -1, joints = -1;
  servos_dead_ = false;
  for (int i = 0; i < n_; ++i) {
    const FaultSpec& f = specs_[static_cast<std::size_t>(i)];
    FaultOutcome& o = out_[static_cast<std::size_t>(i)];
    const bool on = active(i, rel);
    if (on && !o.started) {
      o.started = true;
      o.start_ns = t_ns;
      o.reasons_before = prev_reasons_;
      o.health_before = prev_health_;
      if (f.kind == FaultKind::kLimp) {
        if (f.target == FaultTarget::kServo) {
          limp_->set_servo_limp(f.joint, true);
        } else {
          for (int j = 0; j < out.joints.n_joints; ++j) limp_->set_servo_limp(j, true);
        }
      }
      if (f.kind == FaultKind::kOverrun) stall(clock_, end_rel_ns_[i] - start_rel_ns_[i]);
    }
    if (!on && o.started && !o.ended) {
      o.ended = true;
      o.end_ns = t_ns;
      if (f.kind == FaultKind::kLimp) {
        if (f.target == FaultTarget::kServo) {
          limp_->set_servo_limp(f.joint, false);
        } else {
          for (int j = 0; j < out.joints.n_joints; ++j) limp_->set_servo_limp(j, false);
        }
      }
    }
    if (!on) continue;
    switch (f.target) {
      case FaultTarget::kCurrentBoard: cur = i; break;
      case FaultTarget::kImu: imu = i; break;
      case FaultTarget::kServos:
        if (f.kind != FaultKind::kLimp) joints = i;
        if (f.kind == FaultKind::kDead) servos_dead_ = true;
        break;
      case FaultTarget::kServo:
        if (f.kind == FaultKind::kNan && f.joint < out.joints.n_joints) {
          out.joints.q_rad[static_cast<std::size_t>(f.joint)] = kNaN;
        }
        break;
      case FaultTarget::kLoop: break;
    }
  }

  lost_now_ = false;
  // A silent device: the driver keeps its last sample, which ages into kSampleStale; gone for
  // device_lost_after_ns it is a lost device.
  const auto silent = [&](int which, bool dead, int64_t rx_ns, int64_t max_age_ns,
                          uint32_t& flags) {
    if (t_ns - rx_ns > max_age_ns) flags |= kSampleStale;
    if (!dead) return;
    if (down_since_ns_[which] < 0) down_since_ns_[which] = t_ns;
    if (t_ns - down_since_ns_[which] >= timing_.device_lost_after_ns) lost_now_ = true;
  };

  if (cur < 0) {
    held_current_.have = true;
    held_current_.current = out.current;
    down_since_ns_[0] = -1;
  } else {
    const FaultSpec& f = specs_[static_cast<std::size_t>(cur)];
    CurrentCounts& c = out.current;
    switch (f.kind) {
      case FaultKind::kStale:
      case FaultKind::kDead:
        if (held_current_.have) {
          c = held_current_.current;
          silent(0, f.kind == FaultKind::kDead, c.t_rx_ns, timing_.current_max_age_ns, c.flags);
        } else {
          c = CurrentCounts{};
        }
        break;
      case FaultKind::kStuck:
        if (held_current_.have) c.counts = held_current_.current.counts;
        break;
      case FaultKind::kNan:
        for (int k = 0; k < c.n_channels; ++k) c.counts[static_cast<std::size_t>(k)] = 0xFFFF;
        break;
      case FaultKind::kNoise:
        for (int k = 0; k < c.n_channels; ++k) {
          auto& v = c.counts[static_cast<std::size_t>(k)];
          const double sigma_counts = f.sigma_A * timing_.current_counts_per_A[static_cast<std::size_t>(k)];
          const double n = std::round(static_cast<double>(v) + sigma_counts * rng_.gaussian());
          v = static_cast<uint16_t>(std::clamp(n, 0.0, static_cast<double>(timing_.current_max_counts)));
        }
        break;
      default: break;
    }
  }

  if (imu < 0) {
    held_imu_.have = true;
    held_imu_.imu = out.imu;
    down_since_ns_[1] = -1;
  } else {
    const FaultSpec& f = specs_[static_cast<std::size_t>(imu)];
    ImuReading& m = out.imu;
    switch (f.kind) {
      case FaultKind::kStale:
      case FaultKind::kDead:
        if (held_imu_.have) {
          m = held_imu_.imu;
          silent(1, f.kind == FaultKind::kDead, m.t_rx_ns, timing_.imu_max_age_ns, m.flags);
        } else {
          m = ImuReading{};
        }
        break;
      case FaultKind::kStuck:
        if (held_imu_.have) {
          m.gyro_radps = held_imu_.imu.gyro_radps;
          m.accel_mps2 = held_imu_.imu.accel_mps2;
        }
        break;
      case FaultKind::kNan:
        m.gyro_radps = {kNaN, kNaN, kNaN};
        m.accel_mps2 = {kNaN, kNaN, kNaN};
        break;
      case FaultKind::kNoise:
        for (int k = 0; k < 3; ++k) {
          m.gyro_radps[static_cast<std::size_t>(k)] += f.sigma_imu * rng_.gaussian();
          m.accel_mps2[static_cast<std::size_t>(k)] += f.sigma_imu * rng_.gaussian();
        }
        break;
      default: break;
    }
  }

  if (joints < 0) {
    held_joints_.have = true;
    held_joints_.joints = out.joints;
    down_since_ns_[2] = -1;
  } else {
    const FaultSpec& f = specs_[static_cast<std::size_t>(joints)];
    JointFeedback& jf = out.joints;
    if (f.kind == FaultKind::kNan) {
      for (int j = 0; j < jf.n_joints; ++j) jf.q_rad[static_cast<std::size_t>(j)] = kNaN;
    } else if (held_joints_.have) {  // stale, dead
      jf = held_joints_.joints;
      silent(2, f.kind == FaultKind::kDead, jf.t_rx_ns, timing_.joints_max_age_ns, jf.flags);
    } else {
      jf = JointFeedback{};
    }
  }
  if (lost_now_) out.fault |= kDriverFaultDeviceLost;
}

void FaultyRobot::write(int64_t t_ns, const JointCommand& cmd) {
  if (!servos_dead_) inner_.write(t_ns, cmd);  // a dead bus delivers nothing: servos hold
}

void FaultyRobot::observe(int64_t t_ns, uint32_t safe_reasons, uint32_t health, bool overran) {
  for (int i = 0; i < n_; ++i) {
    FaultOutcome& o = out_[static_cast<std::size_t>(i)];
    if (!o.started || (o.ended && o.safe_mode_left)) continue;
    const FaultSpec& f = specs_[static_cast<std::size_t>(i)];
    const uint32_t new_r = safe_reasons & ~o.reasons_before;
    const uint32_t new_h = health & ~o.health_before;
    const bool new_overrun = overran && t_ns > o.start_ns && f.kind == FaultKind::kOverrun;
    o.reasons_caused |= new_r;
    o.health_caused |= new_h;
    if (new_overrun) o.overran = true;
    if (o.detected_ns < 0 && (new_r != 0 || new_h != 0 || new_overrun)) o.detected_ns = t_ns;
    if (lost_now_ && f.kind == FaultKind::kDead && !o.ended) o.device_lost = true;
    if (o.ended && safe_reasons == 0) {
      o.safe_mode_left = true;
      if (o.reasons_caused != 0) o.safe_mode_left_ns = t_ns;
    }
  }
  prev_reasons_ = safe_reasons;
  prev_health_ = health;
}

}  // namespace poise::faults
