#pragma once
// The board's side of the serial line, free of registers: what to send, given the host's
// command bytes, the tick counter and the latest ADC snapshot. The AVR main loop and the
// host-side emulators both run exactly this code.
//
// The board starts in legacy mode (answers each '?' with one ASCII line) so that the
// thesis's host software keeps working. 'F' switches to streaming frames every
// frame_period_ticks (a current frame, then an IMU frame when an IMU is fitted); 'S' stops
// streaming. While streaming, '?' still gets its legacy line, between frames.

#include <stdint.h>

#include "drivers/firmware/adc_scheduler.hpp"
#include "drivers/firmware/frame_format.hpp"
#include "drivers/firmware/legacy_format.hpp"

namespace poise {
namespace fw {

// Room for one current frame and one IMU frame.
static const uint8_t kBoardTxBytes = kMaxFrameBytes + kHeaderBytes + 2 * kImuValues + kCrcBytes;

class BoardProtocol {
 public:
  BoardProtocol(uint8_t n_channels, uint16_t frame_period_ticks)
      : n_(n_channels > kMaxChannels ? kMaxChannels : n_channels), clock_(frame_period_ticks) {}

  bool streaming() const { return streaming_; }

  // One byte from the host. Writes a legacy reply into out (>= legacy_reply_bytes(16)) when
  // asked for one and returns its length; 0 otherwise. Unknown bytes are ignored.
  uint8_t on_host_byte(uint8_t b, const uint16_t* counts, uint8_t* out) {
    if (b == kCmdLegacyPoll) return encode_legacy_reply(out, counts, n_);
    if (b == kCmdStartFramed) streaming_ = true;
    if (b == kCmdStopFramed) streaming_ = false;
    return 0;
  }

  // Called every main-loop pass with the free-running tick. When streaming and a frame is
  // due, writes it (and an IMU frame if imu_raw is not null: gyro xyz, accel xyz) into out
  // (>= kBoardTxBytes) and returns the length; 0 otherwise.
  uint8_t on_tick(uint16_t now, const uint16_t* counts, const int16_t* imu_raw, uint8_t* out) {
    if (!streaming_ || !clock_.due(now)) return 0;
    uint8_t len = encode_frame(out, kTypeCurrents, seq_currents_++, counts, n_);
    if (imu_raw != 0) {
      uint16_t v[kImuValues];
      for (uint8_t i = 0; i < kImuValues; ++i) v[i] = static_cast<uint16_t>(imu_raw[i]);
      len =
          static_cast<uint8_t>(len + encode_frame(out + len, kTypeImu, seq_imu_++, v, kImuValues));
    }
    return len;
  }

  uint32_t frames_skipped() const { return clock_.skipped(); }
  // Ticks until the next frame is due (0: due now); meaningful while streaming.
  uint16_t ticks_to_next_frame(uint16_t now) const { return clock_.ticks_to_next(now); }

 private:
  uint8_t n_;
  FrameClock clock_;
  bool streaming_ = false;
  uint16_t seq_currents_ = 0;
  uint16_t seq_imu_ = 0;
};

}  // namespace fw
}  // namespace poise
