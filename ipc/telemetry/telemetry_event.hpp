#pragma once
// Something that happened, as opposed to the per-cycle state in TelemetryRecord: a push was
// classified, the policy changed state, safe mode was entered, a fault was seen. The RT
// thread pushes these into their own rt::SpscRing<TelemetryEvent>; they are published
// reliable and transient-local, so a monitor that starts late still sees the latest ones.

#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace poise {

enum class TelemetryEventKind : uint8_t {
  kInfo = 0,
  kClassification = 1,    // region, sagittal_dir, coronal_dir, magnitude, magnitude_Nm set
  kPolicyTransition = 2,  // from_state -> to_state, reason
  kSafeModeEntered = 3,   // flags: safe-mode reasons
  kSafeModeLeft = 4,
  kFault = 5,  // flags: which fault
};

const char* to_string(TelemetryEventKind kind);

struct TelemetryEvent {
  static constexpr std::size_t kTextSize = 48;  // matches string<47> in the IDL

  uint64_t cycle = 0;
  int64_t t_ns = 0;
  TelemetryEventKind kind = TelemetryEventKind::kInfo;
  int32_t region = 0;       // PushRegion
  int8_t sagittal_dir = 0;  // as Estimate::sagittal_dir
  int8_t coronal_dir = 0;
  uint8_t magnitude = 0;    // MagnitudeClass
  uint8_t reason = 0;       // TransitionReason
  double magnitude_Nm = 0.0;
  int32_t from_state = 0;   // BalanceState
  int32_t to_state = 0;
  uint32_t flags = 0;       // safe-mode reasons (safe mode entered), fault bits (fault)
  char text[kTextSize] = {};  // NUL-terminated, short human-readable note

  // RT-safe: copies at most kTextSize - 1 bytes and terminates.
  void set_text(const char* s) {
    std::size_t n = 0;
    if (s != nullptr) {
      for (; n + 1 < kTextSize && s[n] != '\0'; ++n) text[n] = s[n];
    }
    text[n] = '\0';
  }
};

static_assert(std::is_trivially_copyable_v<TelemetryEvent>);

}  // namespace poise
