#pragma once
// What a driver hands the pipeline each cycle, and what the pipeline hands back. Plain,
// fixed-size, trivially copyable structs: they travel through lock-free rings and are
// written verbatim into recordings.

#include <array>
#include <cstdint>
#include <type_traits>

namespace poise {

inline constexpr int kMaxCurrentChannels = 16;  // the Arduino Mega has 16 analogue inputs
inline constexpr int kMaxJoints = 24;           // TigerBot has 23 DOF

// Validity bits shared by every input sample. Zero means good.
enum SampleFlags : uint32_t {
  kSampleMissing = 1u << 0,   // no sample has ever arrived
  kSampleStale = 1u << 1,     // older than the configured maximum age
  kSampleCorrupt = 1u << 2,   // a frame failed its checksum or parse (the last good one is kept)
  kSampleOutOfRange = 1u << 3,
};

// One reading of every current-sense channel, as the board's ADC reports it.
struct CurrentCounts {
  int64_t t_rx_ns = 0;   // reception time, loop clock (CLOCK_MONOTONIC or virtual)
  uint32_t seq = 0;      // board sequence number (framed protocol) or reception count
  uint16_t n_channels = 0;
  std::array<uint16_t, kMaxCurrentChannels> counts{};  // raw ADC counts, 0..2^bits - 1
  uint32_t flags = kSampleMissing;                     // SampleFlags
};

// One IMU reading in the IMU's own frame (mounted at the neck).
struct ImuReading {
  int64_t t_rx_ns = 0;
  std::array<double, 3> gyro_radps{};   // angular rate, IMU frame. Unit: [rad/s]
  std::array<double, 3> accel_mps2{};   // specific force, IMU frame. Unit: [m/s^2]
  uint32_t flags = kSampleMissing;
};

// Measured joint state where the hardware has it (Dynamixel, simulator); hobby servos on an
// SSC-32 report nothing, and then flags says kSampleMissing.
struct JointFeedback {
  int64_t t_rx_ns = 0;
  uint16_t n_joints = 0;
  std::array<double, kMaxJoints> q_rad{};      // measured angle, description's joint order
  std::array<double, kMaxJoints> current_A{};  // signed motor current where measured
  uint32_t flags = kSampleMissing;
};

// A driver that cannot go on (the simulator diverged, a bus is gone for good) says so here;
// the pipeline turns it into its safe stance and the program into exit code 1.
enum DriverFault : uint32_t {
  kDriverFaultNone = 0,
  kDriverFaultSimUnstable = 1u << 0,  // NaN or exploding state in the physics
  kDriverFaultDeviceLost = 1u << 1,   // a device vanished and could not be reopened
  kDriverFaultEndOfInput = 1u << 2,   // a recording has no more cycles
};

// Everything the pipeline reads in one cycle.
struct SensorFrame {
  CurrentCounts current;
  ImuReading imu;
  JointFeedback joints;
  uint32_t fault = kDriverFaultNone;  // DriverFault bits
};

// The pipeline's output for one cycle: joint targets, already within joint and rate limits.
struct JointCommand {
  int64_t t_ns = 0;  // loop time of the cycle that produced it
  uint16_t n_joints = 0;
  std::array<double, kMaxJoints> q_rad{};  // commanded angle, description's joint order
};

static_assert(std::is_trivially_copyable_v<SensorFrame>);
static_assert(std::is_trivially_copyable_v<JointCommand>);

}  // namespace poise
