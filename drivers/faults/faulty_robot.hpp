#pragma once
// Faults injected at the driver boundary: a RobotIo that wraps another (the simulated robot) and
// changes what its read() returns and what its write() delivers, where a real board's failure
// would show, on the schedule of FaultSpecs (fault_spec.hpp). The estimator and the pipeline see
// only what a failing device would hand them. A stale or dead device is flagged as HwRobot flags
// it (kSampleStale past the hardware's max_age, kDriverFaultDeviceLost past
// device_lost_after_ms), so the same limits apply to the simulated faults as to the hardware.
// Limp servos act in the simulator's actuator (LimpServos); an overrun stalls the calling thread
// (a virtual clock is advanced instead). observe() follows, cycle by cycle, what each fault
// caused: when it was detected, the safe-mode reasons, when safe mode was left.
//
// Not copyable. Construction allocates; read/write/observe are RT-safe and allocation-free.

#include <array>
#include <cstdint>
#include <vector>

#include "drivers/faults/fault_spec.hpp"
#include "drivers/io/robot_io.hpp"
#include "drivers/io/servo_faults.hpp"
#include "drivers/sim/sim_rng.hpp"
#include "rt/loop_clock.hpp"

namespace poise::faults {

// What the emulated hardware would do (config/hw/*.yaml: the boards' max_age_ms and
// device_lost_after_ms). Unit: [ns]
struct FaultTiming {
  int64_t current_max_age_ns = 50'000'000;
  int64_t imu_max_age_ns = 25'000'000;
  int64_t joints_max_age_ns = 30'000'000;
  int64_t device_lost_after_ns = 1'000'000'000;
  int current_max_counts = 1023;  // the ADC's full scale: noise cannot read beyond it
  // Each current channel's counts per ampere (est::ChannelCalibration::counts_per_A): a
  // current_board noise burst's sigma_A becomes counts through it. 0: not given (then a current
  // noise fault is refused).
  std::array<double, kMaxCurrentChannels> current_counts_per_A{};
};

// What one fault did (observe()). Times are loop times; -1: never.
struct FaultOutcome {
  bool started = false;
  bool ended = false;       // its duration passed (a fault without one never ends)
  int64_t start_ns = -1;
  int64_t end_ns = -1;
  int64_t detected_ns = -1;       // first cycle with a reason, health bit or overrun it caused
  uint32_t reasons_caused = 0;    // SafeReason bits that appeared while it acted
  uint32_t health_caused = 0;     // SensorHealth bits that appeared while it acted
  bool overran = false;           // the loop counted an overrun while it acted
  bool safe_mode_left = false;    // after it ended, safe mode was left (or never entered)
  int64_t safe_mode_left_ns = -1; // when (the cycle the safe stance was released)
  bool device_lost = false;       // it made the driver report kDriverFaultDeviceLost
  uint32_t reasons_before = 0, health_before = 0;  // active when it started
};

class FaultyRobot final : public RobotIo {
 public:
  static constexpr int kMaxFaults = 32;

  // Not RT-safe. inner must outlive this; limp may be null (then limp faults are refused with
  // ConfigError), clock is where an overrun stalls (a VirtualClock is advanced).
  FaultyRobot(RobotIo& inner, const std::vector<FaultSpec>& faults, const FaultTiming& timing,
              uint64_t seed, LimpServos* limp, rt::LoopClock* clock);

  void activate() override { inner_.activate(); }
  void deactivate() override { inner_.deactivate(); }
  void read(int64_t t_ns, SensorFrame& out) override;
  void write(int64_t t_ns, const JointCommand& cmd) override;

  // RT-safe. After each cycle: its loop time, its safe reasons, the health bits and whether the
  // loop counted an overrun for the cycle before.
  void observe(int64_t t_ns, uint32_t safe_reasons, uint32_t health, bool overran);

  int count() const { return n_; }
  const FaultSpec& spec(int i) const { return specs_[static_cast<std::size_t>(i)]; }
  const FaultOutcome& outcome(int i) const { return out_[static_cast<std::size_t>(i)]; }
  int64_t t0_ns() const { return t0_ns_; }  // loop time of the run's start (first read)

 private:
  struct Held {
    bool have = false;
    CurrentCounts current;
    ImuReading imu;
    JointFeedback joints;
  };
  bool active(int i, int64_t rel_ns) const;

  RobotIo& inner_;
  std::vector<FaultSpec> specs_;
  std::array<int64_t, kMaxFaults> start_rel_ns_{}, end_rel_ns_{};  // end -1: never
  std::array<FaultOutcome, kMaxFaults> out_{};
  int n_ = 0;
  FaultTiming timing_;
  sim::SimRng rng_;
  LimpServos* limp_ = nullptr;
  rt::LoopClock* clock_ = nullptr;
  bool have_t0_ = false;
  int64_t t0_ns_ = 0;
  int64_t last_rel_ns_ = 0;
  Held held_current_, held_imu_, held_joints_;  // the last samples before a fault froze them
  std::array<int64_t, 3> down_since_ns_{-1, -1, -1};  // dead: current board, imu, servos
  bool servos_dead_ = false;
  bool lost_now_ = false;
  uint32_t prev_reasons_ = 0, prev_health_ = 0;
};

}  // namespace poise::faults
