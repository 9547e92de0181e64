#pragma once
// The current-sense board's real firmware image (build/firmware/poise-current-board.elf) run
// in simavr's ATmega2560 at 16 MHz: the board a robot would be flashed with, without the
// board. Around the simulated MCU:
//
// - UART0 to a pseudo-terminal master (the host driver opens the slave, as the USB serial
//   port), at the line's byte rate (the simulated UART's own timing).
// - Every ADC input driven from a voltage per channel (set_input_V): fixed values for tests,
//   or the simulated robot's sensing chain (poise-emu --firmware), sampled when the
//   conversion starts, as the sample-and-hold does. simavr converts whole millivolts as
//   mV·1023/AVcc; the harness scales the input by 1024/1023, so that the count is the
//   datasheet's floor(V·1024/AVcc) to within the 1 mV step (0.2 count).
// - A virtual ITG-3200 (0x68) and ADXL345 (0x53) on the TWI bus: identity, configuration and
//   data registers, auto-incrementing reads; absent chips NACK their address.
// - Test hooks: stall the main loop (the watchdog must reset the board), count resets, log
//   every transmitted byte with its simulated time.
//
// simavr 1.6 (Debian 12) keeps only ADC0..ADC7's input values: ADC8..ADC15 read 0 whatever
// their input, although the firmware selects them correctly (MUX5 in ADCSRB). The harness
// therefore checks the multiplexer the firmware set when each conversion starts, and serves
// ADC8..ADC15 through a reference-voltage mux entry it rewrites for that conversion
// (docs/hardware.md, "The firmware in simavr"). Its TWI master also reports an SLA+W's
// acknowledge with the data-byte status code; the harness reports the datasheet's.
//
// Two ways to run: run_for() advances the simulated time as fast as the host allows (the
// caller's thread; deterministic, for tests), start() runs it in real time on its own
// thread. Threads: set_*() and stats() from any thread; run_for() and the pty bridge on one.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace poise::avr {

inline constexpr int kAdcInputs = 16;

struct AvrBoardConfig {
  std::string elf;           // the firmware image
  int pty_master_fd = -1;    // UART0's far end; -1: no pty (run_for() and send() only)
  uint32_t avcc_mV = 5000;   // AVcc, the firmware's ADC reference
  bool imu_present = true;   // the ITG-3200 and ADXL345 answer on TWI
  bool log_tx = false;       // keep every transmitted byte with its simulated time
  // Serve ADC8..ADC15 around simavr 1.6's limit (see above). false: through simavr's own
  // input IRQs only, where they read 0 (the test that shows the limit).
  bool serve_high_adc = true;
  // Report an SLA+W's acknowledge as the datasheet does (0x18 / 0x20), where simavr 1.6
  // reports the data-byte codes. false: simavr's codes (the test that shows the limit).
  bool twi_addr_status = true;
};

struct AvrBoardStats {
  uint64_t cycles = 0;          // simulated CPU cycles since construction (across resets)
  uint64_t tx_bytes = 0;        // UART0, board to host
  uint64_t rx_bytes = 0;        // UART0, host to board (delivered to the MCU)
  uint64_t resets = 0;          // the MCU restarted from its reset vector (watchdog)
  uint64_t last_reset_ns = 0;   // simulated time of the last one
  uint64_t twi_starts = 0;      // addressed transactions on the bus
  uint64_t twi_nacks = 0;       // addresses no chip acknowledged
  uint64_t imu_data_reads = 0;  // transactions reading the gyro or accel data registers
  uint64_t realtime_lag_ns = 0; // start(): the worst lag behind the wall clock
  std::array<uint64_t, kAdcInputs> conversions{};  // started, per ADC input
  uint64_t mux5_conversions = 0;  // conversions started with ADCSRB.MUX5 set (ADC8..15)
  bool crashed = false;           // simavr stopped the core (bad opcode, sleep with cli)
};

struct TxByte {
  uint64_t t_ns;  // simulated time of the write to UDR0
  uint8_t byte;
};

// The chips' register files, as the firmware left them (tests check its configuration).
struct ImuRegisters {
  std::array<uint8_t, 0x40> itg{};
  std::array<uint8_t, 0x40> adxl{};
};

class AvrBoard {
 public:
  // Throws std::runtime_error when the image cannot be read or simavr has no atmega2560.
  explicit AvrBoard(const AvrBoardConfig& cfg);
  ~AvrBoard();
  AvrBoard(const AvrBoard&) = delete;
  AvrBoard& operator=(const AvrBoard&) = delete;

  // The ADC input voltage of one channel (0..15). Unit: [V]
  void set_input_V(int channel, double v_V);
  // Raw sensor values the chips' data registers hold: gyro x, y, z (ITG-3200 LSB), accel
  // x, y, z (ADXL345 full-resolution LSB).
  void set_imu_raw(const std::array<int16_t, 6>& raw);
  void set_imu_present(bool present);
  // Test hook: from now on the main loop spins in place (interrupts still served, the
  // watchdog never kicked), as firmware stuck in a loop would; cleared by the next reset.
  void stall_main_loop();

  // Bytes for UART0's receiver, delivered at the line's byte rate (as if on the pty).
  void send(const std::vector<uint8_t>& bytes);
  // Runs the MCU for sim_ns of simulated time, as fast as possible (no pty, no pacing).
  void run_for(uint64_t sim_ns);
  // Runs it in real time on a thread, bridging the pty, until stop().
  void start();
  void stop();

  uint64_t sim_ns() const;
  AvrBoardStats stats() const;
  std::vector<TxByte> tx_log() const;
  ImuRegisters imu_registers() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

}  // namespace poise::avr
