#pragma once
// What the location classifiers see of one push: the peak external torque per current channel
// over the classification window (from the onset), and what the gyro did meanwhile. Both
// classifiers (the thesis's rules and the trained discriminant) read the same struct, so the
// comparison between them is on equal terms.
//
// The feature vector (to_vector): each channel's signed peak over the sum of all the leg
// channels' peak magnitudes, then the log of that sum, then the gyro's integrated pitch, roll and
// yaw over the window, each over the sum of their magnitudes (the direction of the fall, and the
// twist that tells a shoulder from the chest when the waist hides it, docs/method.md §7.1 R2/R3),
// then the log of the gyro's peak rate; then the time course: the window cut into kFeatureSegments
// equal segments, each channel's mean signed external torque in each (over the same peak sum), and
// the gyro's pitch, roll and yaw integrals in each (over the same gyro sum). Peaks alone lose the
// order in which the joints load: a push low on the leg loads that leg's ankle first and the
// body's sway reaches the other joints later, a push high up tips the whole body at once.
// Last, each segment's pattern over its own load: each channel's mean signed external torque in
// the segment over L_q, the sum of all channels' |mean| in it, then ln L_q. Over the window's peak
// sum the first segment, where the push alone loads the joints, shrinks when a controller's answer
// later drives the servos to full duty: a soft thigh or shin push that poise answers with a squat
// saturating the ankles has a peak sum of 10–11 N·m against hold's 1.4–1.8 N·m, its first
// segment's load the same 0.6–0.7 N·m under both, and a thigh push then reads like a shin push.
// Over its own load the first segment reads the same under every controller.

#include <array>
#include <cmath>

#include "drivers/io/sensor_frame.hpp"

namespace poise::est {

inline constexpr int kFeatureChannels = kMaxCurrentChannels;
inline constexpr int kFeatureSegments = 4;

struct PushFeatures {
  int n_channels = 0;
  std::array<double, kMaxCurrentChannels> peak_Nm{};  // per channel, ≥ 0
  // The same peaks with the sign of the current's change (a push can unload a joint: a shin push
  // lowers the knees' currents while it raises the ankle's).
  std::array<double, kMaxCurrentChannels> peak_signed_Nm{};
  double gyro_peak_radps = 0;  // largest pitch/roll rate in the window
  double leg_sum_Nm = 0;       // sum of the leg channels' peaks (all but the waist)
  double pitch_int_rad = 0, roll_int_rad = 0, yaw_int_rad = 0;  // ∫ rate dt over the window
  double ankle_sagittal_Nm = 0, ankle_coronal_Nm = 0;           // peaks of the ankle sums per plane
  bool saturated = false;  // a channel saturated within the window
  // The controller's own answer within the window: the largest, over the window, of the leg
  // channels' joints' summed |command − command at the onset|. Zero under a controller that
  // holds its pose; under one that answers the push it says how far the servos were driven,
  // which loads their currents as much as the push does (docs/estimation.md). Unit: [rad]
  double cmd_move_rad = 0;
  // The time course: per segment of the window, Σ over fresh samples of each channel's signed
  // external torque, how many samples, and ∫ pitch, roll, yaw rate dt.
  std::array<std::array<double, kMaxCurrentChannels>, kFeatureSegments> seg_sum_Nm{};
  std::array<int, kFeatureSegments> seg_n{};
  std::array<std::array<double, 3>, kFeatureSegments> seg_gyro_rad{};

  // Σ over the channels but skip of |mean signed external torque| in segment q: how hard the
  // joints were loaded early on. Unit: [N·m]
  double segment_load_Nm(int q, int skip) const {
    const double n_q = seg_n[q] > 0 ? static_cast<double>(seg_n[q]) : 1.0;
    double sum = 0;
    for (int c = 0; c < n_channels; ++c)
      if (c != skip) sum += std::abs(seg_sum_Nm[q][c]) / n_q;
    return sum;
  }
  // How far the body turned in segment q: |∫ pitch rate| + |∫ roll rate|. Unit: [rad]
  double segment_turn_rad(int q) const {
    return std::abs(seg_gyro_rad[q][0]) + std::abs(seg_gyro_rad[q][1]);
  }
  // What the magnitude regression (TrainedParams::magnitude) multiplies: the window's peaks (leg
  // channels' sum, ankle sums, gyro rate), the joints' load in each segment, the commanded
  // motion, the body's turn in each segment, and 1. The time course carries the push where the
  // peaks cannot: a servo at full duty draws its stall current whatever the push, so under a
  // controller that drives the servos (poise's squat) the ankles' peaks are the same for a
  // 3.5 and a 7 N·m push, while the body's turn in each segment still follows the push's
  // impulse before the answer has moved the body (docs/estimation.md, "Training across
  // controllers").
  template <typename Out>
  void magnitude_inputs(int skip, Out& u) const {
    u[0] = leg_sum_Nm;
    u[1] = std::hypot(ankle_sagittal_Nm, ankle_coronal_Nm);
    u[2] = gyro_peak_radps;
    for (int q = 0; q < kFeatureSegments; ++q) u[3 + q] = segment_load_Nm(q, skip);
    u[3 + kFeatureSegments] = cmd_move_rad;
    for (int q = 0; q < kFeatureSegments; ++q) u[4 + kFeatureSegments + q] = segment_turn_rad(q);
    u[4 + 2 * kFeatureSegments] = 1.0;
  }

  // Σ over all channels of |mean signed external torque| in segment q: the segment's own load
  // (to_vector's last entries). Unit: [N·m]
  double segment_own_load_Nm(int q) const {
    const double n_q = seg_n[q] > 0 ? static_cast<double>(seg_n[q]) : 1.0;
    double sum = 0;
    for (int c = 0; c < n_channels; ++c) sum += std::abs(seg_sum_Nm[q][c]) / n_q;
    return sum;
  }

  // Number of entries in the vector for n channels.
  static constexpr int size(int n) {
    return n + 5 + kFeatureSegments * (n + 3) + kFeatureSegments * (n + 1);
  }

  // RT-safe. Writes size(n_channels) values into x.
  template <typename Out>
  void to_vector(Out& x) const {
    const double s = leg_sum_Nm > 1e-6 ? leg_sum_Nm : 1e-6;
    int k = 0;
    for (int c = 0; c < n_channels; ++c) x[k++] = peak_signed_Nm[c] / s;
    x[k++] = std::log(s);
    const double g =
        std::abs(pitch_int_rad) + std::abs(roll_int_rad) + std::abs(yaw_int_rad) + 1e-6;
    x[k++] = pitch_int_rad / g;
    x[k++] = roll_int_rad / g;
    x[k++] = yaw_int_rad / g;
    x[k++] = std::log(gyro_peak_radps + 1e-3);
    for (int q = 0; q < kFeatureSegments; ++q) {
      const double n_q = seg_n[q] > 0 ? static_cast<double>(seg_n[q]) : 1.0;
      for (int c = 0; c < n_channels; ++c) x[k++] = seg_sum_Nm[q][c] / n_q / s;
      for (int a = 0; a < 3; ++a) x[k++] = seg_gyro_rad[q][a] / g;
    }
    for (int q = 0; q < kFeatureSegments; ++q) {
      const double n_q = seg_n[q] > 0 ? static_cast<double>(seg_n[q]) : 1.0;
      const double l_q = segment_own_load_Nm(q) + 1e-6;
      for (int c = 0; c < n_channels; ++c) x[k++] = seg_sum_Nm[q][c] / n_q / l_q;
      x[k++] = std::log(l_q);
    }
  }
};

}  // namespace poise::est
