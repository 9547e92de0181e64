#include "tools/avr_board/avr_board.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <stdexcept>

#include "drivers/firmware/imu_registers.hpp"

extern "C" {
#include <avr_adc.h>
#include <avr_twi.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>
}

namespace poise::avr {

namespace {

namespace imu = poise::fw::imu;

constexpr uint32_t kCpuHz = 16'000'000;
// ATmega2560 data-space addresses (datasheet §33, register summary).
constexpr uint16_t kAdcsrb = 0x7B;
constexpr uint16_t kAdmux = 0x7C;
constexpr uint8_t kMux5Bit = 3;  // ADCSRB.MUX5: ADC8..ADC15 (with ADMUX.MUX4:0)
constexpr uint16_t kTwsr = 0xB9;
constexpr uint16_t kTwcr = 0xBC;
constexpr uint8_t kTwintBit = 7;  // TWCR.TWINT: written as one, it clears (starts the next step)
// TWI master status codes (datasheet table 24-3): SLA+W sent, ACK / NACK; data sent, ACK /
// NACK.
constexpr uint8_t kTwiMtxAdrAck = 0x18, kTwiMtxAdrNack = 0x20;
constexpr uint8_t kTwiMtxDataAck = 0x28, kTwiMtxDataNack = 0x30;
// UART0 at 115200 baud (U2X, UBRR 16 → 117647 baud), 10 bits a byte.
constexpr uint64_t kCyclesPerRxByte = kCpuHz * 10ull / 117647ull;
// The harness's slices: the UART receiver is fed every 800 cycles (50 µs, shorter than a
// byte), the pty bridged and real time kept every 8000 cycles (0.5 ms).
constexpr uint64_t kFeedCycles = 800;
constexpr uint64_t kBridgeCycles = 8000;
// ITG-3200 TEMP_OUT_H: the data block a burst read covers starts here (TEMP, then gyro xyz).
constexpr uint8_t kItgTempOutH = 0x1B;
constexpr int16_t kItgTemp35C = -13200;  // 35 °C + (raw + 13200) / 280

uint64_t ns_of(uint64_t cycles) { return cycles * 1'000'000'000ull / kCpuHz; }

int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

// simavr's own sleep handler waits out the idle time on the wall clock; the harness keeps
// time itself (run_for as fast as possible, start() paced), so an idle CPU only skips ahead.
void no_wall_sleep(avr_t*, avr_cycle_count_t) {}

void quiet_logger(avr_t*, const int level, const char* format, va_list ap) {
  if (level > LOG_ERROR) return;  // simavr's warnings and traces are not the board's output
  std::vfprintf(stderr, format, ap);
}

// One chip on the bus: a register file behind an auto-incrementing pointer.
struct Chip {
  uint8_t addr7 = 0;
  std::array<uint8_t, 0x40> regs{};
  bool selected = false;
  bool reading = false;
  int index = 0;  // bytes of this transaction so far
  uint8_t ptr = 0;
};

}  // namespace

struct AvrBoard::Impl {
  AvrBoardConfig cfg;
  avr_t* avr = nullptr;
  avr_adc_t* adc = nullptr;
  avr_irq_t* adc_irq = nullptr;
  avr_irq_t* twi_in = nullptr;
  avr_irq_t* uart_in = nullptr;

  // Shared with other threads.
  std::array<std::atomic<uint32_t>, kAdcInputs> mv{};
  std::atomic<bool> imu_present{true};
  std::atomic<bool> stall_request{false};
  mutable std::mutex mu;  // guards the fields below it
  std::array<int16_t, 6> imu_raw{};
  std::deque<uint8_t> rx_queue;
  AvrBoardStats published;
  std::vector<TxByte> log;
  ImuRegisters regs_published;

  // The simulation thread's own.
  AvrBoardStats st;
  uint64_t cycle_base = 0;  // cycles before the last reset (simavr restarts its count)
  uint64_t last_cycle = 0;
  uint32_t last_pc = 0;
  bool stalled = false;
  bool xon = true;
  uint64_t next_rx_cycle = 0;
  std::vector<uint8_t> tx_pending;
  std::vector<TxByte> log_pending;
  Chip itg, adxl;
  avr_io_write_t twcr_write = nullptr;  // simavr's own TWCR handler, chained
  void* twcr_param = nullptr;
  bool sla_w_sent = false;  // the master's last bus event was an SLA+W (no data byte since)

  uint64_t cycles() const { return cycle_base + avr->cycle; }

  // --- ADC: each conversion's input, read from the multiplexer the firmware set. ---
  static void on_adc_start(avr_irq_t*, uint32_t, void* param) {
    auto* self = static_cast<Impl*>(param);
    self->adc_start();
  }
  void adc_start() {
    const uint8_t admux = avr->data[kAdmux];
    const bool mux5 = (avr->data[kAdcsrb] >> kMux5Bit) & 1;
    const int mux = (admux & 0x1F) | (mux5 ? 0x20 : 0);
    int ch = -1;
    if (mux < 8) ch = mux;                                     // ADC0..7, single-ended
    if (mux >= 0x20 && mux < 0x28) ch = 8 + (mux - 0x20);      // ADC8..15, single-ended
    if (ch < 0) return;  // differential or internal inputs: the firmware uses none
    ++st.conversions[ch];
    if (mux5) ++st.mux5_conversions;
    const uint32_t v = mv[ch].load(std::memory_order_relaxed);
    if (ch < 8 || !cfg.serve_high_adc) {
      avr_raise_irq(adc_irq + ADC_IRQ_ADC0 + ch, v);
    } else {
      // simavr 1.6 drops ADC8..15's inputs (it stores eight values); its reference-voltage
      // mux kind converts the millivolts held in the entry itself, so this conversion's entry
      // is made to hold the input.
      avr_adc_mux_t m{};
      m.kind = ADC_MUX_REF;
      m.src = static_cast<uint16_t>(v > 0x1FFF ? 0x1FFF : v) & 0x1FFF;
      adc->muxmode[mux] = m;
    }
  }
  // --- TWI: the two chips, or nobody. ---
  static void on_twi(avr_irq_t*, uint32_t value, void* param) {
    static_cast<Impl*>(param)->twi(value);
  }
  void refresh_data(Chip& c) {
    std::array<int16_t, 6> raw;
    {
      std::lock_guard<std::mutex> l(mu);
      raw = imu_raw;
    }
    if (&c == &itg) {
      const int16_t t = kItgTemp35C;
      c.regs[kItgTempOutH] = static_cast<uint8_t>(static_cast<uint16_t>(t) >> 8);
      c.regs[kItgTempOutH + 1] = static_cast<uint8_t>(t & 0xFF);
      for (int i = 0; i < 3; ++i) {  // big-endian
        c.regs[imu::kItgGyroXoutH + 2 * i] = static_cast<uint8_t>(static_cast<uint16_t>(raw[i]) >> 8);
        c.regs[imu::kItgGyroXoutH + 2 * i + 1] = static_cast<uint8_t>(raw[i] & 0xFF);
      }
    } else {
      // Standby (POWER_CTL.Measure clear) holds no samples: the data registers stay zero.
      const bool measuring = (c.regs[imu::kAdxlPowerCtl] & imu::kAdxlMeasure) != 0;
      for (int i = 0; i < 3; ++i) {  // little-endian
        const int16_t a = measuring ? raw[3 + i] : int16_t{0};
        c.regs[imu::kAdxlDataX0 + 2 * i] = static_cast<uint8_t>(a & 0xFF);
        c.regs[imu::kAdxlDataX0 + 2 * i + 1] = static_cast<uint8_t>(static_cast<uint16_t>(a) >> 8);
      }
    }
  }
  void twi(uint32_t value) {
    avr_twi_msg_irq_t v;
    v.u.v = value;
    const uint8_t msg = v.u.twi.msg;
    Chip* chips[2] = {&itg, &adxl};
    if (msg & TWI_COND_STOP) {
      for (Chip* c : chips) c->selected = false;
    }
    sla_w_sent = (msg & TWI_COND_START) && !(v.u.twi.addr & 1);
    if (msg & TWI_COND_START) {
      ++st.twi_starts;
      bool acked = false;
      for (Chip* c : chips) {
        c->selected = imu_present.load(std::memory_order_relaxed) && (v.u.twi.addr >> 1) == c->addr7;
        if (!c->selected) continue;
        c->reading = (v.u.twi.addr & 1) != 0;
        c->index = 0;
        if (c->reading) {
          refresh_data(*c);  // the chips shadow their data during a burst read
          const uint8_t data0 = c == &itg ? imu::kItgGyroXoutH : imu::kAdxlDataX0;
          if (c->ptr == data0) ++st.imu_data_reads;
        }
        acked = true;
        avr_raise_irq(twi_in, avr_twi_irq_msg(TWI_COND_ACK, v.u.twi.addr, 1));
      }
      if (!acked) ++st.twi_nacks;
      return;
    }
    for (Chip* c : chips) {
      if (!c->selected) continue;
      if (msg & TWI_COND_WRITE) {
        avr_raise_irq(twi_in, avr_twi_irq_msg(TWI_COND_ACK, v.u.twi.addr, 1));
        if (c->index == 0) {
          c->ptr = v.u.twi.data & 0x3F;
        } else {
          if (c->ptr != 0) c->regs[c->ptr] = v.u.twi.data;  // the identity is read-only
          c->ptr = static_cast<uint8_t>((c->ptr + 1) & 0x3F);
        }
        ++c->index;
      }
      if (msg & TWI_COND_READ) {
        const uint8_t data = c->regs[c->ptr];
        c->ptr = static_cast<uint8_t>((c->ptr + 1) & 0x3F);
        ++c->index;
        avr_raise_irq(twi_in, avr_twi_irq_msg(TWI_COND_READ, v.u.twi.addr, data));
      }
    }
  }

  // simavr 1.6 reports an SLA+W's acknowledge with the data-byte codes (0x28 / 0x30) where
  // the datasheet's master gives 0x18 / 0x20; firmware that checks the address phase, as
  // this one does, would never find a chip. The status is put right before the TWI
  // interrupt flag is raised (simavr raises the status IRQ first).
  static void on_twi_status(avr_irq_t*, uint32_t value, void* param) {
    auto* self = static_cast<Impl*>(param);
    if (!self->sla_w_sent || !self->cfg.twi_addr_status) return;
    self->sla_w_sent = false;
    uint8_t fixed = 0;
    if (value == kTwiMtxDataAck) fixed = kTwiMtxAdrAck;
    if (value == kTwiMtxDataNack) fixed = kTwiMtxAdrNack;
    if (fixed) self->avr->data[kTwsr] = static_cast<uint8_t>((self->avr->data[kTwsr] & 0x07) | fixed);
  }

  // simavr 1.6 stores the TWCR byte as written, TWINT included, after clearing the flag: the
  // firmware's wait for the next step would see TWINT still set and read a stale status.
  // Writing TWINT as one clears it (datasheet §24.9.2); simavr's own timer raises it again
  // when the bus step completes.
  static void on_twcr_write(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
    auto* self = static_cast<Impl*>(param);
    self->twcr_write(avr, addr, v, self->twcr_param);
    if (self->cfg.twi_addr_status && (v >> kTwintBit) & 1) {
      avr->data[kTwcr] = static_cast<uint8_t>(avr->data[kTwcr] & ~(1u << kTwintBit));
    }
  }

  // --- UART0 ---
  static void on_uart_out(avr_irq_t*, uint32_t value, void* param) {
    auto* self = static_cast<Impl*>(param);
    const auto b = static_cast<uint8_t>(value);
    ++self->st.tx_bytes;
    if (self->cfg.pty_master_fd >= 0) self->tx_pending.push_back(b);
    if (self->cfg.log_tx) self->log_pending.push_back({ns_of(self->cycles()), b});
  }
  static void on_xon(avr_irq_t*, uint32_t, void* param) { static_cast<Impl*>(param)->xon = true; }
  static void on_xoff(avr_irq_t*, uint32_t, void* param) {
    static_cast<Impl*>(param)->xon = false;
  }
  void feed_rx() {
    if (!xon || cycles() < next_rx_cycle) return;
    uint8_t b = 0;
    {
      std::lock_guard<std::mutex> l(mu);
      if (rx_queue.empty()) return;
      b = rx_queue.front();
      rx_queue.pop_front();
    }
    avr_raise_irq(uart_in, b);
    ++st.rx_bytes;
    next_rx_cycle = cycles() + kCyclesPerRxByte;
  }

  // --- the pty, and what other threads see ---
  void bridge() {
    const int fd = cfg.pty_master_fd;
    if (fd >= 0) {
      std::size_t off = 0;
      while (off < tx_pending.size()) {
        const ssize_t w = ::write(fd, tx_pending.data() + off, tx_pending.size() - off);
        if (w <= 0) break;  // nobody reads the slave (or the line is full): the bytes are lost
        off += static_cast<std::size_t>(w);
      }
      tx_pending.clear();
      uint8_t buf[256];
      const ssize_t r = ::read(fd, buf, sizeof buf);
      if (r > 0) {
        std::lock_guard<std::mutex> l(mu);
        rx_queue.insert(rx_queue.end(), buf, buf + r);
      }
    }
    st.cycles = cycles();
    std::lock_guard<std::mutex> l(mu);
    published = st;
    if (!log_pending.empty()) {
      log.insert(log.end(), log_pending.begin(), log_pending.end());
      log_pending.clear();
    }
    regs_published.itg = itg.regs;
    regs_published.adxl = adxl.regs;
  }

  // A stuck main loop: `rjmp .` at the top of flash (never used by the 2.6 KB image), jumped
  // to between two instructions. Interrupts stay as they were; nothing kicks the watchdog.
  void stall() {
    const uint32_t at = (avr->flashend - 1) & ~1u;
    avr->flash[at] = 0xFF;  // rjmp -1 = 0xCFFF, little-endian
    avr->flash[at + 1] = 0xCF;
    avr->pc = at;
    stalled = true;
  }

  // Runs until the cycle count reaches `until`; false if the core stopped.
  bool run_until(uint64_t until) {
    while (cycles() < until) {
      if (stall_request.exchange(false, std::memory_order_relaxed)) stall();
      const uint64_t slice_end = std::min(until, cycles() + kFeedCycles);
      while (cycles() < slice_end) {
        const int state = avr_run(avr);
        if (state == cpu_Done || state == cpu_Crashed) {
          st.crashed = true;
          return false;
        }
        if (avr->cycle < last_cycle) cycle_base += last_cycle;  // simavr's reset zeroed it
        last_cycle = avr->cycle;
        if (avr->pc == avr->reset_pc && last_pc != avr->reset_pc) {
          ++st.resets;
          st.last_reset_ns = ns_of(cycles());
          stalled = false;
        }
        last_pc = avr->pc;
      }
      feed_rx();
    }
    return true;
  }
};

AvrBoard::AvrBoard(const AvrBoardConfig& cfg) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.cfg = cfg;
  m.imu_present.store(cfg.imu_present);
  avr_global_logger_set(quiet_logger);
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(cfg.elf.c_str(), &fw) != 0) {
    throw std::runtime_error(cfg.elf + ": cannot read the firmware image");
  }
  std::snprintf(fw.mmcu, sizeof fw.mmcu, "atmega2560");
  fw.frequency = kCpuHz;
  fw.vcc = fw.avcc = fw.aref = cfg.avcc_mV;
  m.avr = avr_make_mcu_by_name(fw.mmcu);
  if (!m.avr) throw std::runtime_error("simavr has no atmega2560 core");
  avr_init(m.avr);
  m.avr->log = LOG_ERROR;
  m.avr->sleep = &no_wall_sleep;
  avr_load_firmware(m.avr, &fw);
  m.avr->frequency = kCpuHz;
  m.avr->vcc = m.avr->avcc = m.avr->aref = cfg.avcc_mV;

  for (avr_io_t* io = m.avr->io_port; io; io = io->next) {
    if (std::strcmp(io->kind, "adc") == 0) m.adc = reinterpret_cast<avr_adc_t*>(io);
  }
  if (!m.adc) throw std::runtime_error("simavr's atmega2560 has no ADC module");
  m.adc_irq = avr_io_getirq(m.avr, AVR_IOCTL_ADC_GETIRQ, 0);
  avr_irq_register_notify(avr_io_getirq(m.avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER),
                          &Impl::on_adc_start, &m);

  m.itg.addr7 = imu::kItgAddr;
  m.itg.regs[imu::kItgWhoAmI] = imu::kItgAddr;  // bits 6..1 = 0x34, bit 0 = AD0
  m.adxl.addr7 = imu::kAdxlAddr;
  m.adxl.regs[imu::kAdxlDevId] = imu::kAdxlId;
  m.adxl.regs[imu::kAdxlBwRate] = 0x0A;  // power-on defaults (datasheet)
  m.twi_in = avr_io_getirq(m.avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(m.avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT),
                          &Impl::on_twi, &m);
  const auto twcr_io = AVR_DATA_TO_IO(kTwcr);
  m.twcr_write = m.avr->io[twcr_io].w.c;
  m.twcr_param = m.avr->io[twcr_io].w.param;
  if (!m.twcr_write) throw std::runtime_error("simavr's atmega2560 has no TWI module");
  m.avr->io[twcr_io].w.c = &Impl::on_twcr_write;
  m.avr->io[twcr_io].w.param = &m;
  avr_irq_register_notify(avr_io_getirq(m.avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_STATUS),
                          &Impl::on_twi_status, &m);

  uint32_t flags = 0;  // no stdio echo of the board's output on our stdout
  avr_ioctl(m.avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~AVR_UART_FLAG_STDIO;
  avr_ioctl(m.avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  m.uart_in = avr_io_getirq(m.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
  avr_irq_register_notify(avr_io_getirq(m.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          &Impl::on_uart_out, &m);
  avr_irq_register_notify(avr_io_getirq(m.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON),
                          &Impl::on_xon, &m);
  avr_irq_register_notify(avr_io_getirq(m.avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF),
                          &Impl::on_xoff, &m);
  if (cfg.pty_master_fd >= 0) {
    const int fl = fcntl(cfg.pty_master_fd, F_GETFL);
    fcntl(cfg.pty_master_fd, F_SETFL, fl | O_NONBLOCK);
  }
}

AvrBoard::~AvrBoard() {
  stop();
  if (impl_->avr) avr_terminate(impl_->avr);
}

void AvrBoard::set_input_V(int channel, double v_V) {
  if (channel < 0 || channel >= kAdcInputs) return;
  // simavr's converter is mV·1023/AVcc; the datasheet's is V·1024/AVcc.
  const double mV = std::clamp(v_V * 1e3 * 1024.0 / 1023.0, 0.0, 8191.0);
  impl_->mv[channel].store(static_cast<uint32_t>(std::lround(mV)), std::memory_order_relaxed);
}
void AvrBoard::set_imu_raw(const std::array<int16_t, 6>& raw) {
  std::lock_guard<std::mutex> l(impl_->mu);
  impl_->imu_raw = raw;
}
void AvrBoard::set_imu_present(bool present) { impl_->imu_present.store(present); }
void AvrBoard::stall_main_loop() { impl_->stall_request.store(true); }

void AvrBoard::send(const std::vector<uint8_t>& bytes) {
  std::lock_guard<std::mutex> l(impl_->mu);
  impl_->rx_queue.insert(impl_->rx_queue.end(), bytes.begin(), bytes.end());
}

void AvrBoard::run_for(uint64_t sim_ns) {
  Impl& m = *impl_;
  const uint64_t until = m.cycles() + sim_ns * kCpuHz / 1'000'000'000ull;
  while (m.cycles() < until && !m.st.crashed) {
    m.run_until(std::min(until, m.cycles() + kBridgeCycles));
    m.bridge();
  }
}

void AvrBoard::start() {
  stop_.store(false);
  thread_ = std::thread([this] {
    Impl& m = *impl_;
    int64_t wall0 = mono_ns();
    uint64_t sim0 = ns_of(m.cycles());
    while (!stop_.load(std::memory_order_relaxed) && !m.st.crashed) {
      m.run_until(m.cycles() + kBridgeCycles);
      m.bridge();
      // Real time: the simulated clock may run ahead of the wall clock by one bridge slice.
      const int64_t target = wall0 + static_cast<int64_t>(ns_of(m.cycles()) - sim0);
      const int64_t now = mono_ns();
      if (target > now) {
        timespec ts{static_cast<time_t>(target / 1'000'000'000), static_cast<long>(target % 1'000'000'000)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
        }
      } else {
        const auto lag = static_cast<uint64_t>(now - target);
        if (lag > m.st.realtime_lag_ns) m.st.realtime_lag_ns = lag;
        if (lag > 50'000'000) {  // far behind (host overloaded): carry on from now
          wall0 = now;
          sim0 = ns_of(m.cycles());
        }
      }
    }
  });
}

void AvrBoard::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

uint64_t AvrBoard::sim_ns() const { return ns_of(stats().cycles); }

AvrBoardStats AvrBoard::stats() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->published;
}

std::vector<TxByte> AvrBoard::tx_log() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->log;
}

ImuRegisters AvrBoard::imu_registers() const {
  std::lock_guard<std::mutex> l(impl_->mu);
  return impl_->regs_published;
}

}  // namespace poise::avr
