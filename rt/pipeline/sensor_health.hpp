#pragma once
// What a failing sensor can hide from the age and range checks: values that keep arriving,
// with fresh time stamps, but no longer change (an ADC or IMU frozen), and a servo gone limp
// (its drive gives nothing, so its supply current sits at the servo's idle draw while the
// joints around it carry the load it dropped). Runs on every frame between the driver's read
// and the estimator: it hands the estimator a copy of the frame in which a frozen sample is
// flagged kSampleStale (it carries no new information) and joint feedback that is not finite is
// flagged kSampleCorrupt (the estimator and the policy then use the commanded angles, as with
// servos that report nothing), and returns what it found as HealthBits, which the safety
// supervisor turns into reasons. init may allocate; step is RT-safe and allocation-free.
//
// Why idle and a loaded partner mean limp: a joint that stops carrying its share passes it to
// the same joint of the other leg (the model's symmetric stance), and a push that unloads one
// leg's joint does so for a fraction of a second, a limp servo for good. The hold is what tells
// them apart: on healthy pushes the model's static gravity torque on the unloaded joint is as
// large as on a limp one (the push's own force and the legs' squeeze carry the joint, which a
// static model cannot see). What is ruled out is a joint that carries nothing: a leg off the
// floor. A frame counts toward the hold only where the joint must carry load: the model's
// gravity torque on it asks limp_model_load_A, or the rest of its leg (its other judged
// servos) draws limp_leg_load_share of its standing load over idle, so its foot bears weight.
// The model alone is not enough: in the pose that counters a chest push the body's weight
// passes close to the hip's axis and the model asks under 0.03 A of the hip in most frames
// while the knee beside a limp hip still draws 0.8 of its standing current. A leg off the floor
// unloads its knee as well as its hip. And the load a limp servo dropped is on its partner: on
// average over the spell the partner carries more than its own standing draw by at least
// limp_partner_take of the limp servo's standing draw (0.97-9.1 times it in every limp spell
// measured), which tells a limp servo from a healthy one that a push left at idle, its foot
// down and the model asking nothing of it (its partner had taken 0.19 of it over 0.6 s in the
// longest such spell measured). Where a healthy servo's load did pass to its partner, as it
// can for half a second after a push, only the hold tells them apart. The partner need carry
// the load in only a share of the spell's frames: after a push the body's sway takes it off
// the partner for a while, never off a limp servo. docs/faults.md gives the longest idle spell
// measured under pushes and the model's torques on both.
//
// Why repeats mean frozen: the ADC's noise (about half a count on every channel, the sim YAML's
// adc_noise_V and the board's) never gives the same counts on every channel off the rails for
// current_frozen_frames frames in a row, nor an IMU the same six values for imu_frozen_samples
// samples; docs/faults.md gives the longest runs measured on healthy frames.
//
// Why a large second difference means noise: the current counts come through the board's input
// filter (an RC) and the gyro's rates through its low-pass (98 Hz) and the body's inertia, so a
// healthy sample changes from one frame to the next only as much as the filter lets a change of
// load through, while a burst of independent noise of sigma gives a second difference
// (x[k] - 2 x[k-1] + x[k-2]) of sqrt(6) sigma on every channel at once, whatever the filter.
// How much of a change of load one frame shows is the filter's: a step of current shows
// 1 - exp(-dt/tau) of itself in the first frame dt after it, 2 % on the thesis board (47 ms RC),
// 63 % on the fast board (1 ms RC, which passes the servos' own current steps). So each
// channel's second difference is taken in amps (its counts through the board's counts per
// ampere) and divided by that share: the change of load, in amps, that the frames would have to
// carry to show it. A servo's load changes by about an ampere in a hard push on either board;
// a burst of noise after the filter, divided by the thesis board's 2 %, by tens. The test is
// the root mean square of these over all channels (off the rails) and the last noise_window
// frames, against current_noise_A (current) or of the gyro's second differences against
// gyro_noise_radps; docs/faults.md gives the largest values measured on healthy frames of
// both boards under the estimation campaign's pushes, and the burst each board can tell from
// a push. The accelerometer is not judged: the feet's contacts in a hard push give it second
// differences of 2 m/s^2 RMS, as large as a burst's.
//
// Why cancelling first differences mean noise too: a filter that passes a servo's steps (the
// fast board's) makes a burst smaller than those steps look like load to the second
// differences, but not to their sign pattern. Independent noise of sigma on the readings gives
// successive first differences (x[k] - x[k-1], x[k-1] - x[k-2]) whose product is -sigma^2 on
// average, whatever the signal under it; a change of load through an RC keeps its sign from one
// frame to the next, a positive product. So minus that product, in A^2, averaged over the
// noise_window frames, is the noise's own variance on each channel; its lower quartile over the
// channels (a burst on the board's frames is on every channel at once; the servos chattering
// in a hard push, which the fast board's filter passes, on up to half of them) against
// current_noise_sigma_A^2 is the second current test. docs/faults.md
// gives its healthy peaks on both boards and the smallest burst it finds within the goal.

#include <array>
#include <cstdint>
#include <span>

#include "drivers/io/sensor_frame.hpp"

namespace poise::rt {

enum HealthBits : uint32_t {
  kHealthCurrentFrozen = 1u << 0,    // every current channel off the rails repeats exactly
  kHealthImuFrozen = 1u << 1,        // the IMU's six values repeat exactly
  kHealthServoLimp = 1u << 2,        // a loaded channel fell to its idle draw and stays there
  kHealthJointsNonFinite = 1u << 3,  // joint feedback that is not a number
  kHealthJointsUnusable = 1u << 4,   // joint feedback flagged stale or corrupt by the driver
  kHealthCurrentNoisy = 1u << 5,     // the current counts jump more than any filtered load can
  kHealthImuNoisy = 1u << 6,         // the gyro's rates jump more than its low-pass lets through
};

struct HealthConfig {
  int current_frozen_frames = 8;   // new frames in a row with identical counts: frozen
  int imu_frozen_samples = 4;      // new IMU samples in a row with identical values: frozen
  double limp_learn_s = 1.0;         // each channel's standing draw: its mean over this time
  double limp_min_load_A = 0.1;       // only a channel standing this far over idle is judged
  double limp_idle_margin_A = 0.012;  // within this of its idle draw a channel is "at idle"
  double limp_partner_rise_A = 0.03;  // the other leg's same joint has taken on this much more
  double limp_hold_s = 0.75;          // at idle this long, the partner loaded in ...
  double limp_partner_share = 0.5;    // ... this share of those frames at least, and ...
  double limp_partner_take = 0.5;     // ... over them on average this share of the servo's own
                                      // standing draw more than its own standing draw: limp
  double limp_gap_s = 0.02;           // a break this short does not end the spell
  double limp_model_load_A = 0.03;    // ... while the model's torque on the joint asks this much,
  double limp_leg_load_share = 0.5;   // or the rest of its leg draws this share of its standing load
  int noise_window = 8;               // new frames (samples) the second differences are taken over
  // Their RMS over the channels, each in amps over the share of a step its filter passes in
  // one frame (the change of load the frames would carry), beyond this: noisy. Unit: [A]
  double current_noise_A = 2.0;
  // The noise's own sigma in the readings, from how successive first differences cancel: minus
  // their mean product over the last noise_window frames, each channel's, the lower quartile
  // over the channels, its root; beyond this: noisy. Unit: [A]
  double current_noise_sigma_A = 0.04;
  double gyro_noise_radps = 0.25;      // the gyro's three axes, beyond this: noisy [rad/s]
};
constexpr int kMaxNoiseWindow = 64;

// The current channels as the pipeline sees them: each one's idle draw in counts (the servo's
// idle current through the channel's calibration), its counts per ampere and its input filter's
// time constant (the board's: est::ChannelCalibration), the channel of the same joint in the
// other leg (-1: none), the leg its joint belongs to, and the ADC's full scale.
struct HealthChannels {
  int n_channels = 0;
  std::array<double, kMaxCurrentChannels> idle_counts{};
  std::array<double, kMaxCurrentChannels> counts_per_A{};
  std::array<double, kMaxCurrentChannels> filter_tau_s{};  // the RC before the ADC; 0: none
  std::array<int, kMaxCurrentChannels> partner{};
  std::array<int, kMaxCurrentChannels> joint{};  // the joint its servo drives (robot order), -1: none
  std::array<double, kMaxCurrentChannels> Nm_per_A{};  // the servo's torque constant
  std::array<int, kMaxCurrentChannels> leg = no_leg();  // its joint's leg (0, 1), -1: none
  int max_counts = 1023;

  static constexpr std::array<int, kMaxCurrentChannels> no_leg() {
    std::array<int, kMaxCurrentChannels> a{};
    for (int& x : a) x = -1;
    return a;
  }
};

class SensorHealth final {
 public:
  void init(const HealthConfig& config, const HealthChannels& channels);

  // RT-safe. checked: in, with what this found flagged. Returns HealthBits. tau_model_Nm: what
  // the robot model says each joint's servo carries now, in the robot description's joint order
  // (the estimator's gravity torque of the cycle before, Estimate::tau_gravity_Nm); empty: no
  // model, and then no channel is judged limp.
  uint32_t step(const SensorFrame& in, std::span<const double> tau_model_Nm, int64_t t_ns,
                SensorFrame& checked);

  int limp_channel() const { return limp_channel_; }  // the first limp channel, -1: none
  // The noise tests' statistics at the last step, as a fraction of their bounds (1: noisy), and
  // their peaks since init: what a healthy run's margin is.
  double current_noise() const { return current_noise_.level; }
  double current_noise_sigma() const { return sigma_level_; }
  double imu_noise() const { return imu_noise_.level; }
  double current_noise_peak() const { return current_noise_.peak; }
  double current_noise_sigma_peak() const { return sigma_peak_; }
  double imu_noise_peak() const { return imu_noise_.peak; }
  // The limp test's statistic at the last step: the longest spell going on, in seconds, of any
  // channel at idle with its partner loaded in limp_partner_share of its frames and by
  // limp_partner_take on average (limp at limp_hold_s): what a healthy run's margin is. 0: none.
  double limp_spell_s() const { return limp_spell_s_; }

 private:
  // Which frames a difference is taken over. A gap (a frame missing, corrupt, stale, frozen)
  // starts it again; a frame whose interval to the one before differs by more than half from
  // the interval before that (a stalled loop, a late frame) is not judged, since its
  // differences span unequal steps.
  struct FrameSpacing {
    int history = 0;                  // consecutive usable frames seen
    int64_t t1_ns = 0, t2_ns = 0;     // the last two usable frames' reception times
    void reset() { history = 0; }
    bool judge(int64_t t_ns) const {
      if (history < 2) return false;
      const int64_t a = t_ns - t1_ns, b = t1_ns - t2_ns;
      return a > 0 && b > 0 && 2 * (a > b ? a - b : b - a) <= (a < b ? a : b);
    }
    void shift(int64_t t_ns) { t2_ns = t1_ns, t1_ns = t_ns, ++history; }
  };
  // The mean of a per-value statistic over the last `window` frames (a ring of each frame's sum
  // and value count) as its root against a bound: the level (1: noisy; a mean at or below 0
  // gives 0), and its peak since init.
  struct WindowRms {
    std::array<double, kMaxNoiseWindow> sum{};
    std::array<int, kMaxNoiseWindow> n{};
    int head = 0, filled = 0;
    double level = 0, peak = 0;
    void reset() { head = filled = 0, level = 0; }
    // One new frame's sum over count values; returns the level once the window holds `window`
    // frames, else 0.
    double add(double s, int count, int window, double bound);
  };

  HealthConfig cfg_;
  HealthChannels ch_;
  // Frozen current.
  bool have_current_ = false;
  uint32_t last_seq_ = 0;
  int64_t last_current_rx_ns_ = 0;
  std::array<uint16_t, kMaxCurrentChannels> last_counts_{};
  int current_repeats_ = 0;
  // Frozen IMU.
  bool have_imu_ = false;
  int64_t last_imu_rx_ns_ = 0;
  std::array<double, 6> last_imu_{};
  int imu_repeats_ = 0;
  // Noise: the previous two usable frames, and the tests on them: the current's second
  // differences as load change (current_noise_) and its successive first differences'
  // cancelling (current_sigma_), the gyro's second differences.
  std::array<uint16_t, kMaxCurrentChannels> prev2_counts_{};
  std::array<double, 6> prev2_imu_{};
  FrameSpacing current_frames_, imu_frames_;
  WindowRms current_noise_, imu_noise_;
  // The current's second test: each channel's product of successive first differences, in A^2
  // (NaN: not judged in that frame), over the last noise_window frames, a ring; its level and
  // peak as the WindowRms's.
  std::array<std::array<double, kMaxCurrentChannels>, kMaxNoiseWindow> anti_A2_{};
  int anti_head_ = 0, anti_filled_ = 0;
  double sigma_level_ = 0, sigma_peak_ = 0;
  // The current board's noise tests start again: their frames no longer follow on.
  void reset_current_noise() {
    current_frames_.reset();
    current_noise_.reset();
    anti_head_ = anti_filled_ = 0, sigma_level_ = 0;
  }
  void add_sigma(const std::array<double, kMaxCurrentChannels>& frame, int n, int window);
  // Limp.
  bool started_ = false;
  int64_t t_start_ns_ = 0;
  bool learned_ = false;
  int learn_n_ = 0;
  std::array<double, kMaxCurrentChannels> load_sum_{}, baseline_{};
  std::array<int64_t, kMaxCurrentChannels> idle_since_ns_{};  // -1: not at idle
  std::array<int64_t, kMaxCurrentChannels> idle_last_ns_{};   // the spell's last idle frame
  std::array<int32_t, kMaxCurrentChannels> spell_frames_{}, spell_partner_frames_{};
  std::array<double, kMaxCurrentChannels> spell_partner_rise_A_{};  // summed over the spell
  int limp_channel_ = -1;
  double limp_spell_s_ = 0;
};

}  // namespace poise::rt
