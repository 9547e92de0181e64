#pragma once
// Which ADC channel to convert next, and what to do with each result: the board's sampling
// plan, kept free of registers so the host can test it.
//
// The Mega's ADC has one sample-and-hold behind a multiplexer. After the multiplexer moves,
// the first conversion still carries charge from the previous channel (the RC filters in
// front of the inputs are 1 kΩ, so the S/H cap settles slowly), so it is thrown away. Then
// `oversample` conversions are summed and averaged (rounded). Channels go round-robin in
// configured order; when the last channel of a sweep is done, the averaged counts of the
// whole sweep become the snapshot that the next frame or legacy reply sends.
//
// At 16 MHz with the ADC prescaler at 128 one conversion takes 13 ADC clocks = 104 µs, so a
// sweep takes n_channels × (1 + oversample) × 104 µs: 11 channels × 5 = 5.72 ms, well inside
// a 10 ms (100 Hz) frame period. sweep_period_us() computes it for any configuration.

#include <stdint.h>

namespace poise {
namespace fw {

static const uint8_t kAdcMaxChannels = 16;
static const uint16_t kAdcConversionUs = 104;  // 13 ADC clocks at 125 kHz

class AdcScheduler {
 public:
  // pins: the ADC input of each channel, in channel order (0..15 on the Mega); n <= 16;
  // oversample in 1..64 (so the 16-bit sum of 10-bit counts cannot overflow).
  AdcScheduler(const uint8_t* pins, uint8_t n, uint8_t oversample)
      : n_(n > kAdcMaxChannels ? kAdcMaxChannels : n),
        oversample_(oversample == 0 ? 1 : (oversample > 64 ? 64 : oversample)) {
    for (uint8_t i = 0; i < n_; ++i) pins_[i] = pins[i];
    for (uint8_t i = 0; i < kAdcMaxChannels; ++i) snapshot_[i] = 0;
  }

  uint8_t n_channels() const { return n_; }
  // The input the multiplexer must select for the conversion now starting.
  uint8_t current_pin() const { return pins_[channel_]; }
  uint8_t current_channel() const { return channel_; }

  // One conversion finished with raw (0..1023) on current_pin(). Returns true when it
  // completed a sweep (a new snapshot is ready). Called from the ADC interrupt.
  bool on_conversion(uint16_t raw) {
    if (n_ == 0) return false;
    if (discard_) {
      discard_ = false;
      return false;
    }
    sum_ = static_cast<uint16_t>(sum_ + (raw > 1023 ? 1023 : raw));
    if (++taken_ < oversample_) return false;
    working_[channel_] = static_cast<uint16_t>((sum_ + oversample_ / 2) / oversample_);
    sum_ = 0;
    taken_ = 0;
    discard_ = n_ > 1;  // one channel never moves the multiplexer
    if (++channel_ < n_) return false;
    channel_ = 0;
    for (uint8_t i = 0; i < n_; ++i) snapshot_[i] = working_[i];
    ++sweeps_;
    return true;
  }

  // The last complete sweep's averaged counts (in channel order).
  const uint16_t* snapshot() const { return snapshot_; }
  uint32_t sweeps() const { return sweeps_; }

  uint32_t sweep_period_us() const {
    return static_cast<uint32_t>(n_) * (oversample_ + (n_ > 1 ? 1u : 0u)) * kAdcConversionUs;
  }

 private:
  uint8_t pins_[kAdcMaxChannels] = {};
  uint16_t working_[kAdcMaxChannels] = {};
  uint16_t snapshot_[kAdcMaxChannels];
  uint8_t n_;
  uint8_t oversample_;
  uint8_t channel_ = 0;
  uint8_t taken_ = 0;
  uint16_t sum_ = 0;
  bool discard_ = true;  // the very first conversion after power-up is discarded too
  uint32_t sweeps_ = 0;
};

// Decides, from a free-running tick counter, when a frame is due: every `period_ticks`
// ticks, without drift (the next deadline is the previous one plus the period, not now
// plus the period), and counting the frames it had to skip because the main loop was late.
class FrameClock {
 public:
  explicit FrameClock(uint16_t period_ticks) : period_(period_ticks == 0 ? 1 : period_ticks) {}
  // True if a frame is due at tick `now` (wrap-safe 16-bit arithmetic).
  bool due(uint16_t now) {
    if (static_cast<int16_t>(static_cast<uint16_t>(now - next_)) < 0) return false;
    next_ = static_cast<uint16_t>(next_ + period_);
    while (static_cast<int16_t>(static_cast<uint16_t>(now - next_)) >= 0) {
      next_ = static_cast<uint16_t>(next_ + period_);
      ++skipped_;
    }
    return true;
  }
  uint32_t skipped() const { return skipped_; }
  // Ticks from now until the next frame is due; 0 when it is due or overdue.
  uint16_t ticks_to_next(uint16_t now) const {
    const int16_t d = static_cast<int16_t>(static_cast<uint16_t>(next_ - now));
    return d > 0 ? static_cast<uint16_t>(d) : 0;
  }

 private:
  uint16_t period_;
  uint16_t next_ = 0;
  uint32_t skipped_ = 0;
};

}  // namespace fw
}  // namespace poise
