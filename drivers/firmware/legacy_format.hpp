#pragma once
// The current-sense board's legacy reply (thesis §12.3, docs/method.md §3), shared by firmware and
// host. On '?', the board answers every channel's count plus 1000 as exactly four ASCII
// digits (1000..2023), in channel order, no separators, then "\r\n" — the terminator the
// thesis left unspecified, chosen so that a line-oriented reader (and a terminal) can frame
// it. Freestanding: only <stdint.h>.

#include <stdint.h>

namespace poise {
namespace fw {

static const uint16_t kLegacyOffset = 1000;
static const uint8_t kLegacyDigits = 4;

inline uint8_t legacy_reply_bytes(uint8_t n_channels) {
  return static_cast<uint8_t>(kLegacyDigits * n_channels + 2);
}

// Writes the reply into out (at least legacy_reply_bytes(n) long); counts above 1023 are
// sent as 1023 (the ADC cannot produce them). Returns the length.
inline uint8_t encode_legacy_reply(uint8_t* out, const uint16_t* counts, uint8_t n) {
  uint8_t k = 0;
  for (uint8_t i = 0; i < n; ++i) {
    uint16_t v = static_cast<uint16_t>((counts[i] > 1023 ? 1023 : counts[i]) + kLegacyOffset);
    out[k + 3] = static_cast<uint8_t>('0' + v % 10);
    v = static_cast<uint16_t>(v / 10);
    out[k + 2] = static_cast<uint8_t>('0' + v % 10);
    v = static_cast<uint16_t>(v / 10);
    out[k + 1] = static_cast<uint8_t>('0' + v % 10);
    out[k] = static_cast<uint8_t>('0' + v / 10);
    k = static_cast<uint8_t>(k + kLegacyDigits);
  }
  out[k++] = '\r';
  out[k++] = '\n';
  return k;
}

}  // namespace fw
}  // namespace poise
