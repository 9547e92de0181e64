#include "rt/pipeline/sensor_health.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace poise::rt {

double SensorHealth::WindowRms::add(double s_frame, int count, int window, double bound) {
  sum[static_cast<std::size_t>(head)] = s_frame;
  n[static_cast<std::size_t>(head)] = count;
  head = (head + 1) % window;
  if (filled < window) ++filled;
  level = 0;
  if (filled == window) {
    double s = 0;
    int m = 0;
    for (int i = 0; i < window; ++i) {
      s += sum[static_cast<std::size_t>(i)];
      m += n[static_cast<std::size_t>(i)];
    }
    if (m > 0 && s > 0) level = std::sqrt(s / m) / bound;
  }
  if (level > peak) peak = level;
  return level;
}

void SensorHealth::add_sigma(const std::array<double, kMaxCurrentChannels>& frame, int n,
                             int window) {
  anti_A2_[static_cast<std::size_t>(anti_head_)] = frame;
  anti_head_ = (anti_head_ + 1) % window;
  if (anti_filled_ < window) ++anti_filled_;
  sigma_level_ = 0;
  if (anti_filled_ < window) return;
  // Each channel's mean over the frames it was judged in; the lower quartile of those over the
  // channels, so that the channels whose load chatters frame to frame in a hard push (the fast
  // board's filter passes it: 5 of 11 in a hard knee push) do not make it, while a burst on the
  // board's frames, on every channel at once, does.
  std::array<double, kMaxCurrentChannels> mean{};
  int m = 0;
  for (int k = 0; k < n; ++k) {
    double s = 0;
    int count = 0;
    for (int i = 0; i < window; ++i) {
      const double v = anti_A2_[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
      if (std::isnan(v)) continue;
      s += v;
      ++count;
    }
    if (2 * count >= window) mean[static_cast<std::size_t>(m++)] = s / count;
  }
  if (m == 0) return;
  auto mid = mean.begin() + m / 4;
  std::nth_element(mean.begin(), mid, mean.begin() + m);
  if (*mid > 0) sigma_level_ = std::sqrt(*mid) / cfg_.current_noise_sigma_A;
  if (sigma_level_ > sigma_peak_) sigma_peak_ = sigma_level_;
}

void SensorHealth::init(const HealthConfig& config, const HealthChannels& channels) {
  *this = SensorHealth{};
  cfg_ = config;
  if (cfg_.noise_window < 1) cfg_.noise_window = 1;
  if (cfg_.noise_window > kMaxNoiseWindow) cfg_.noise_window = kMaxNoiseWindow;
  ch_ = channels;
  idle_since_ns_.fill(-1);
}

uint32_t SensorHealth::step(const SensorFrame& in, std::span<const double> tau_model_Nm,
                            int64_t t_ns, SensorFrame& checked) {
  checked = in;
  uint32_t bits = 0;
  const int n = in.current.n_channels < ch_.n_channels ? in.current.n_channels : ch_.n_channels;

  // Frozen current: count new frames whose counts on every channel off the rails (0 and full
  // scale, where a saturated channel legitimately repeats) equal the previous frame's.
  const CurrentCounts& c = in.current;
  const bool usable_current = (c.flags & (kSampleMissing | kSampleCorrupt)) == 0;
  const int w = cfg_.noise_window;
  if (!usable_current || (c.flags & kSampleStale) != 0) reset_current_noise();
  if (usable_current) {
    const bool fresh = !have_current_ || c.seq != last_seq_ || c.t_rx_ns != last_current_rx_ns_;
    if (fresh && (c.flags & kSampleStale) == 0) {
      // Noise: differences over this frame and the two before it, on the channels off the rails
      // in all three (a saturated channel's jump to full scale is not noise).
      if (current_frames_.judge(c.t_rx_ns)) {
        // The frame interval the differences span (the two are within half of each other,
        // judge()), for the share of a step each channel's filter passes in one frame.
        const double dt_s = static_cast<double>(c.t_rx_ns - current_frames_.t2_ns) * 0.5e-9;
        double sq = 0;
        int judged = 0;
        std::array<double, kMaxCurrentChannels> anti;
        anti.fill(std::numeric_limits<double>::quiet_NaN());
        for (int k = 0; k < n; ++k) {
          const auto kk = static_cast<std::size_t>(k);
          const int a = c.counts[kk], b = last_counts_[kk], d = prev2_counts_[kk];
          const int top = ch_.max_counts;
          if (a == 0 || b == 0 || d == 0 || a >= top || b >= top || d >= top) continue;
          const double per_A = ch_.counts_per_A[kk], tau_s = ch_.filter_tau_s[kk];
          if (!(per_A > 0)) continue;
          const double share = tau_s > 0 ? 1.0 - std::exp(-dt_s / tau_s) : 1.0;
          const double load_A = static_cast<double>(a - 2 * b + d) / (per_A * share);
          sq += load_A * load_A;
          // Independent noise of sigma on the readings gives successive first differences whose
          // product is -sigma^2 on average; a change of load through the filter, one that keeps
          // its sign from frame to frame, a positive product.
          anti[kk] = -static_cast<double>(a - b) * static_cast<double>(b - d) / (per_A * per_A);
          ++judged;
        }
        current_noise_.add(sq, judged, w, cfg_.current_noise_A);
        add_sigma(anti, n, w);
      }
      current_frames_.shift(c.t_rx_ns);
      prev2_counts_ = last_counts_;
    }
    if (current_noise_.level >= 1.0 || sigma_level_ >= 1.0) {
      bits |= kHealthCurrentNoisy;
      checked.current.flags |= kSampleCorrupt;
    }
    if (fresh) {
      int judged = 0;
      bool same = have_current_;
      for (int k = 0; k < n; ++k) {
        const uint16_t v = c.counts[static_cast<std::size_t>(k)];
        if (v == 0 || v >= ch_.max_counts) continue;
        ++judged;
        if (v != last_counts_[static_cast<std::size_t>(k)]) same = false;
      }
      current_repeats_ = (same && judged > 0) ? current_repeats_ + 1 : 0;
      have_current_ = true;
      last_seq_ = c.seq;
      last_current_rx_ns_ = c.t_rx_ns;
      last_counts_ = c.counts;
    }
    if (current_repeats_ >= cfg_.current_frozen_frames) {
      bits |= kHealthCurrentFrozen;
      checked.current.flags |= kSampleStale;
      reset_current_noise();
    }
  }

  // Frozen IMU: new samples (a new reception time) bit-identical to the previous one.
  const ImuReading& m = in.imu;
  const bool usable_imu = (m.flags & (kSampleMissing | kSampleCorrupt | kSampleStale)) == 0;
  if (!usable_imu) {
    imu_frames_.reset();
    imu_noise_.reset();
  }
  if ((m.flags & (kSampleMissing | kSampleCorrupt)) == 0) {
    if (!have_imu_ || m.t_rx_ns != last_imu_rx_ns_) {
      std::array<double, 6> v{m.gyro_radps[0], m.gyro_radps[1], m.gyro_radps[2],
                              m.accel_mps2[0], m.accel_mps2[1], m.accel_mps2[2]};
      bool finite = true;  // a NaN is corrupt (the estimator's check), not frozen
      for (double x : v) finite = finite && std::isfinite(x);
      if (!finite) {
        imu_frames_.reset();
        imu_noise_.reset();
      } else if (usable_imu) {
        if (imu_frames_.judge(m.t_rx_ns)) {  // the gyro's three axes (see the header: not the accel)
          double g = 0;
          for (std::size_t i = 0; i < 3; ++i) {
            const double dg = v[i] - 2 * last_imu_[i] + prev2_imu_[i];
            g += dg * dg;
          }
          imu_noise_.add(g, 3, w, cfg_.gyro_noise_radps);
        }
        imu_frames_.shift(m.t_rx_ns);
        prev2_imu_ = last_imu_;
      }
      const bool same =
          finite && have_imu_ && std::memcmp(v.data(), last_imu_.data(), sizeof v) == 0;
      imu_repeats_ = same ? imu_repeats_ + 1 : 0;
      have_imu_ = true;
      last_imu_rx_ns_ = m.t_rx_ns;
      last_imu_ = v;
    }
    if (imu_repeats_ >= cfg_.imu_frozen_samples) {
      bits |= kHealthImuFrozen;
      checked.imu.flags |= kSampleStale;
      imu_frames_.reset();
      imu_noise_.reset();
    }
  }
  if (imu_noise_.level >= 1.0) {
    bits |= kHealthImuNoisy;
    checked.imu.flags |= kSampleCorrupt;
  }

  // Joint feedback: flagged by the driver, or not finite.
  const JointFeedback& jf = in.joints;
  if ((jf.flags & (kSampleStale | kSampleCorrupt | kSampleOutOfRange)) != 0) {
    bits |= kHealthJointsUnusable;
  } else if ((jf.flags & kSampleMissing) == 0) {
    for (int j = 0; j < jf.n_joints; ++j) {
      if (!std::isfinite(jf.q_rad[static_cast<std::size_t>(j)])) {
        bits |= kHealthJointsNonFinite;
        checked.joints.flags |= kSampleCorrupt;
        break;
      }
    }
  }

  // Limp: learn each channel's standing draw, then watch the loaded ones for a fall to idle.
  if (!started_) {
    started_ = true;
    t_start_ns_ = t_ns;
  }
  limp_channel_ = -1;
  limp_spell_s_ = 0;
  if (usable_current && (checked.current.flags & (kSampleStale | kSampleCorrupt)) == 0 && n > 0) {
    if (!learned_) {
      for (int k = 0; k < n; ++k) load_sum_[static_cast<std::size_t>(k)] += c.counts[static_cast<std::size_t>(k)];
      ++learn_n_;
      if (static_cast<double>(t_ns - t_start_ns_) * 1e-9 >= cfg_.limp_learn_s) {
        learned_ = true;
        for (int k = 0; k < n; ++k)
          baseline_[static_cast<std::size_t>(k)] = load_sum_[static_cast<std::size_t>(k)] / learn_n_;
      }
    } else if (!tau_model_Nm.empty()) {
      // Without the model (the IMU-only estimator) nothing is judged: the leg's rule below has
      // been measured on healthy pushes only beside the model's (docs/faults.md).
      const auto hold_ns = static_cast<int64_t>(cfg_.limp_hold_s * 1e9);
      const auto gap_ns = static_cast<int64_t>(cfg_.limp_gap_s * 1e9);
      // What each leg's judged channels draw over idle now and standing, in amps: whether the
      // leg bears weight (below).
      std::array<double, 2> leg_now_A{}, leg_standing_A{};
      std::array<double, kMaxCurrentChannels> now_A{}, standing_A{};
      std::array<bool, kMaxCurrentChannels> judged{};  // standing limp_min_load_A over idle
      for (int k = 0; k < n; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const double per_A = ch_.counts_per_A[kk];
        if (!(per_A > 0) || baseline_[kk] - ch_.idle_counts[kk] < cfg_.limp_min_load_A * per_A)
          continue;
        judged[kk] = true;
        standing_A[kk] = (baseline_[kk] - ch_.idle_counts[kk]) / per_A;
        now_A[kk] = (static_cast<double>(c.counts[kk]) - ch_.idle_counts[kk]) / per_A;
        const int leg = ch_.leg[kk];
        if (leg == 0 || leg == 1) {
          leg_now_A[static_cast<std::size_t>(leg)] += now_A[kk];
          leg_standing_A[static_cast<std::size_t>(leg)] += standing_A[kk];
        }
      }
      for (int k = 0; k < n; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const int p = ch_.partner[kk];
        const double per_A = ch_.counts_per_A[kk];
        if (p < 0 || p >= n || !judged[kk] || !(ch_.counts_per_A[static_cast<std::size_t>(p)] > 0))
          continue;
        const auto pp = static_cast<std::size_t>(p);
        const bool at_idle = static_cast<double>(c.counts[kk]) - ch_.idle_counts[kk] <=
                             cfg_.limp_idle_margin_A * per_A;
        const bool partner_loaded = static_cast<double>(c.counts[pp]) - baseline_[pp] >=
                                    cfg_.limp_partner_rise_A * ch_.counts_per_A[pp];
        const int j = ch_.joint[kk];
        const double model_A = j >= 0 && static_cast<std::size_t>(j) < tau_model_Nm.size() &&
                                       ch_.Nm_per_A[kk] > 0
                                   ? std::abs(tau_model_Nm[static_cast<std::size_t>(j)]) / ch_.Nm_per_A[kk]
                                   : 0.0;
        const bool model_loaded = model_A >= cfg_.limp_model_load_A;
        // The rest of its leg (its other judged servos) drawing its share of their standing load:
        // the foot bears weight, so the joint carries load whatever the model's static torque
        // in a pose that counters a push (header). A leg off the floor unloads them all.
        const int leg = ch_.leg[kk];
        bool leg_loaded = false;
        if (leg == 0 || leg == 1) {
          const auto ll = static_cast<std::size_t>(leg);
          const double rest_standing_A = leg_standing_A[ll] - standing_A[kk];
          leg_loaded = rest_standing_A > 0 &&
                       leg_now_A[ll] - now_A[kk] >= cfg_.limp_leg_load_share * rest_standing_A;
        }
        if (at_idle && (model_loaded || leg_loaded)) {
          // A spell goes on across a break no longer than limp_gap_s (a count of noise above the
          // margin). The partner need not carry the load throughout: the body's sway after a
          // push moves it off the partner for a while (0.15 s under a limp hip), never off a
          // limp servo.
          if (idle_since_ns_[kk] < 0 || t_ns - idle_last_ns_[kk] > gap_ns) {
            idle_since_ns_[kk] = t_ns;
            spell_frames_[kk] = spell_partner_frames_[kk] = 0;
            spell_partner_rise_A_[kk] = 0;
          }
          idle_last_ns_[kk] = t_ns;
          ++spell_frames_[kk];
          if (partner_loaded) ++spell_partner_frames_[kk];
          spell_partner_rise_A_[kk] +=
              (static_cast<double>(c.counts[pp]) - baseline_[pp]) / ch_.counts_per_A[pp];
          // The load a limp servo dropped is on its partner: on average over the spell the
          // partner carries limp_partner_take of the servo's own standing draw over its own.
          const bool taken = spell_partner_rise_A_[kk] >=
                             cfg_.limp_partner_take * standing_A[kk] * spell_frames_[kk];
          if (taken && spell_partner_frames_[kk] >= cfg_.limp_partner_share * spell_frames_[kk]) {
            const double spell_s = static_cast<double>(t_ns - idle_since_ns_[kk]) * 1e-9;
            if (spell_s > limp_spell_s_) limp_spell_s_ = spell_s;
            if (t_ns - idle_since_ns_[kk] >= hold_ns && limp_channel_ < 0) limp_channel_ = k;
          }
        } else if (idle_since_ns_[kk] >= 0 && t_ns - idle_last_ns_[kk] > gap_ns) {
          idle_since_ns_[kk] = -1;
        }
      }
      if (limp_channel_ >= 0) bits |= kHealthServoLimp;
    }
  }
  return bits;
}

}  // namespace poise::rt
