#include "drivers/dynamixel/dxl_protocol.hpp"

#include <algorithm>

namespace poise::hw::dxl {

uint16_t crc16(const uint8_t* data, std::size_t n, uint16_t crc) {
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<uint16_t>(crc ^ (data[i] << 8));
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x8005)
                           : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::size_t build_packet(uint8_t* out, std::size_t cap, uint8_t id, uint8_t instruction,
                         const uint8_t* params, std::size_t n_params) {
  if (cap < 10) return 0;
  std::size_t k = 0;
  out[k++] = 0xFF;
  out[k++] = 0xFF;
  out[k++] = 0xFD;
  out[k++] = 0x00;
  out[k++] = id;
  k += 2;  // length, filled in below
  const std::size_t body = k;
  out[k++] = instruction;
  for (std::size_t i = 0; i < n_params; ++i) {
    if (k + 1 > cap) return 0;
    out[k++] = params[i];
    if (k - body >= 3 && out[k - 3] == 0xFF && out[k - 2] == 0xFF && out[k - 1] == 0xFD) {
      if (k + 1 > cap) return 0;
      out[k++] = 0xFD;
    }
  }
  if (k + 2 > cap) return 0;
  const std::size_t len = k - body + 2;
  if (len > 0xFFFF) return 0;
  out[5] = static_cast<uint8_t>(len & 0xFF);
  out[6] = static_cast<uint8_t>(len >> 8);
  const uint16_t crc = crc16(out, k);
  out[k++] = static_cast<uint8_t>(crc & 0xFF);
  out[k++] = static_cast<uint8_t>(crc >> 8);
  return k;
}

std::size_t build_sync_read(uint8_t* out, std::size_t cap, uint16_t addr, uint16_t len,
                            const uint8_t* ids, std::size_t n_ids) {
  std::array<uint8_t, 4 + 253> p{};
  if (n_ids > 253) return 0;
  p[0] = static_cast<uint8_t>(addr & 0xFF);
  p[1] = static_cast<uint8_t>(addr >> 8);
  p[2] = static_cast<uint8_t>(len & 0xFF);
  p[3] = static_cast<uint8_t>(len >> 8);
  std::copy(ids, ids + n_ids, p.begin() + 4);
  return build_packet(out, cap, kBroadcastId, kInstSyncRead, p.data(), 4 + n_ids);
}

std::size_t build_sync_write(uint8_t* out, std::size_t cap, uint16_t addr, uint16_t len,
                             const uint8_t* ids, const uint8_t* data, std::size_t n_ids) {
  std::array<uint8_t, 4 + 512> p{};
  const std::size_t n = 4 + n_ids * (1 + std::size_t{len});
  if (n > p.size()) return 0;
  p[0] = static_cast<uint8_t>(addr & 0xFF);
  p[1] = static_cast<uint8_t>(addr >> 8);
  p[2] = static_cast<uint8_t>(len & 0xFF);
  p[3] = static_cast<uint8_t>(len >> 8);
  std::size_t k = 4;
  for (std::size_t i = 0; i < n_ids; ++i) {
    p[k++] = ids[i];
    for (uint16_t b = 0; b < len; ++b) p[k++] = data[i * len + b];
  }
  return build_packet(out, cap, kBroadcastId, kInstSyncWrite, p.data(), n);
}

void PacketParser::reset() { len_ = want_ = 0; }

bool PacketParser::push(uint8_t byte) {
  completed_in_rescan_ = false;
  const bool done = feed(byte);
  return done || completed_in_rescan_;
}

bool PacketParser::feed(uint8_t byte) {
  static constexpr uint8_t kHeader[4] = {0xFF, 0xFF, 0xFD, 0x00};
  if (len_ < 4) {
    if (byte == kHeader[len_]) {
      buf_[len_++] = byte;
      return false;
    }
    // A mismatch: FF FF FF... keeps the last two FFs as a possible header start.
    if (len_ == 2 && byte == 0xFF) {
      ++stats_.garbage_bytes;
      return false;
    }
    stats_.garbage_bytes += len_;
    len_ = 0;
    if (byte == 0xFF) {
      buf_[len_++] = byte;
    } else {
      ++stats_.garbage_bytes;
    }
    return false;
  }
  buf_[len_++] = byte;
  if (len_ == 7) {
    const std::size_t len = buf_[5] | (buf_[6] << 8);
    // INST + CRC at least (3); status packets also carry the error byte, but a bare
    // instruction (ping) does not.
    if (len < 3 || 7 + len > buf_.size()) {
      ++stats_.bad_length;
      reject_and_rescan();
      return false;
    }
    want_ = 7 + len;
  }
  if (want_ != 0 && len_ == want_) return finish();
  return false;
}

void PacketParser::reject_and_rescan() {
  std::array<uint8_t, kMaxPacketBytes> rest{};
  const std::size_t n = len_ - 1;
  std::copy(buf_.begin() + 1, buf_.begin() + static_cast<std::ptrdiff_t>(len_), rest.begin());
  ++stats_.garbage_bytes;
  len_ = want_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (feed(rest[i])) completed_in_rescan_ = true;
  }
}

bool PacketParser::finish() {
  const uint16_t crc = crc16(buf_.data(), len_ - 2);
  const uint16_t got = static_cast<uint16_t>(buf_[len_ - 2] | (buf_[len_ - 1] << 8));
  if (crc != got) {
    ++stats_.crc_errors;
    reject_and_rescan();
    return false;
  }
  Packet p;
  p.id = buf_[4];
  p.instruction = buf_[7];
  // Destuff the parameters (bytes 8 .. len-3). The stuffed field starts at the instruction
  // (as build_packet stuffs it): an instruction byte of FF already begins an FF FF FD run.
  std::size_t n = 0;
  int ff_run = p.instruction == 0xFF ? 1 : 0;  // trailing FF FF FD seen in the output
  bool bad = false;
  for (std::size_t i = 8; i + 2 < len_; ++i) {
    const uint8_t b = buf_[i];
    if (ff_run == 3) {
      ff_run = 0;
      if (b == 0xFD) continue;  // the stuffing byte
      bad = true;
    }
    if (n >= kMaxParams) {
      bad = true;
      break;
    }
    p.params[n++] = b;
    if (b == 0xFF) {
      ff_run = ff_run >= 2 ? 2 : ff_run + 1;
    } else if (b == 0xFD && ff_run == 2) {
      ff_run = 3;
    } else {
      ff_run = 0;
    }
  }
  len_ = want_ = 0;
  if (bad || ff_run == 3) {
    ++stats_.bad_stuffing;
    return false;
  }
  p.n_params = static_cast<uint16_t>(n);
  packet_ = p;
  ++stats_.packets_ok;
  return true;
}

}  // namespace poise::hw::dxl
