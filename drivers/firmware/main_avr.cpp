// The current-sense board's firmware: Arduino Mega 2560 (ATmega2560, 16 MHz).
//
// - ADC: AVcc (5 V) reference, prescaler 128 (125 kHz, 104 µs a conversion), one conversion
//   at a time started from its own completion interrupt; fw::AdcScheduler decides the
//   channel order, discards the first conversion after each multiplexer move and averages.
//   Sweeps run back to back in legacy mode. While streaming, each sweep is started
//   kSweepLeadTicks before its frame is due and the chain rests after it, so a frame carries
//   counts at most a sweep old (about 1..7 ms) instead of up to a sweep plus a frame period.
// - UART0 (the USB serial port): 115200 baud 8N1 (U2X, UBRR 16: 117647 baud, +2.1 %, what
//   the Arduino core uses too), interrupt-driven receive and transmit rings.
// - Timer1: 1 kHz tick; frames every 10 ticks (100 Hz) once the host sent 'F'.
// - TWI at 400 kHz: the ITG-3200 + ADXL345 (if fitted) read at 200 Hz while streaming, sent as
//   IMU frames; an IMU that does not answer is looked for again once a second.
// - Watchdog 250 ms: a hung bus or loop resets the board, and the host sees silence.
// - Between passes, when no interrupt brought work during the pass, the CPU idles
//   (SLEEP_MODE_IDLE) until the next one; timers, ADC and UART run on. In a simulator the
//   idle cycles are skipped, which makes the image several times cheaper to run.
//
// Protocol logic lives in fw::BoardProtocol (shared with the host and tested there); this
// file is only the glue to the registers.

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <util/atomic.h>

#include "drivers/firmware/adc_scheduler.hpp"
#include "drivers/firmware/board_protocol.hpp"
#include "drivers/firmware/imu_registers.hpp"

namespace {

using namespace poise::fw;

const uint8_t kChannels = 11;
const uint8_t kPins[kChannels] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
const uint8_t kOversample = 4;
const uint16_t kFramePeriodTicks = 10;  // 1 kHz ticks: 100 Hz frames
const uint16_t kImuRetryTicks = 1000;   // an absent IMU is looked for once a second
// A sweep (11 × 5 × 104 µs = 5.72 ms) plus a tick of margin for interrupt latency.
const uint16_t kSweepLeadTicks = 7;

AdcScheduler g_adc(kPins, kChannels, kOversample);
volatile bool g_sweep_ready = false;
volatile bool g_adc_paced = false;  // streaming: the chain stops after each sweep
volatile bool g_adc_idle = false;   // it has stopped; the main loop starts the next sweep
volatile uint16_t g_ticks = 0;

// Rings: power-of-two sizes, one producer and one consumer each (ISR and main loop).
const uint8_t kRxSize = 32, kTxSize = 128;
volatile uint8_t g_rx[kRxSize];
volatile uint8_t g_rx_head = 0, g_rx_tail = 0;
volatile uint8_t g_tx[kTxSize];
volatile uint8_t g_tx_head = 0, g_tx_tail = 0;

void adc_select(uint8_t pin) {
  ADMUX = static_cast<uint8_t>((1 << REFS0) | (pin & 0x07));
  if (pin & 0x08) {
    ADCSRB |= (1 << MUX5);
  } else {
    ADCSRB &= static_cast<uint8_t>(~(1 << MUX5));
  }
}

void uart_init() {
  UCSR0A = (1 << U2X0);
  UBRR0 = 16;
  UCSR0B = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);
  UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);
}

void uart_write(const uint8_t* p, uint8_t n) {
  for (uint8_t i = 0; i < n; ++i) {
    const uint8_t next = static_cast<uint8_t>((g_tx_head + 1) & (kTxSize - 1));
    while (next == g_tx_tail) wdt_reset();  // full: the UDRE interrupt drains it
    g_tx[g_tx_head] = p[i];
    g_tx_head = next;
    UCSR0B |= (1 << UDRIE0);
  }
}

bool uart_read(uint8_t& b) {
  if (g_rx_head == g_rx_tail) return false;
  b = g_rx[g_rx_tail];
  g_rx_tail = static_cast<uint8_t>((g_rx_tail + 1) & (kRxSize - 1));
  return true;
}

// TWI master with bounded waits, so a missing or stuck IMU cannot hang the loop.
bool twi_wait() {
  for (uint16_t i = 0; i < 2000; ++i) {
    if (TWCR & (1 << TWINT)) return true;
  }
  return false;
}
bool twi_start(uint8_t addr_rw) {
  TWCR = (1 << TWINT) | (1 << TWSTA) | (1 << TWEN);
  if (!twi_wait()) return false;
  TWDR = addr_rw;
  TWCR = (1 << TWINT) | (1 << TWEN);
  if (!twi_wait()) return false;
  const uint8_t s = TWSR & 0xF8;
  return s == 0x18 || s == 0x40;  // SLA+W or SLA+R acknowledged
}
void twi_stop() { TWCR = (1 << TWINT) | (1 << TWSTO) | (1 << TWEN); }
bool twi_write_byte(uint8_t b) {
  TWDR = b;
  TWCR = (1 << TWINT) | (1 << TWEN);
  return twi_wait() && (TWSR & 0xF8) == 0x28;
}
bool twi_write_reg(uint8_t addr, uint8_t reg, uint8_t v) {
  const bool ok =
      twi_start(static_cast<uint8_t>(addr << 1)) && twi_write_byte(reg) && twi_write_byte(v);
  twi_stop();
  return ok;
}
bool twi_read_regs(uint8_t addr, uint8_t reg, uint8_t* out, uint8_t n) {
  bool ok = twi_start(static_cast<uint8_t>(addr << 1)) && twi_write_byte(reg) &&
            twi_start(static_cast<uint8_t>((addr << 1) | 1));
  for (uint8_t i = 0; ok && i < n; ++i) {
    const bool last = i + 1 == n;
    TWCR = static_cast<uint8_t>((1 << TWINT) | (1 << TWEN) | (last ? 0 : (1 << TWEA)));
    ok = twi_wait();
    out[i] = TWDR;
  }
  twi_stop();
  return ok;
}

bool imu_init() {
  uint8_t id = 0;
  if (!twi_read_regs(imu::kItgAddr, imu::kItgWhoAmI, &id, 1) ||
      (id & imu::kItgIdMask) != imu::kItgId) {
    return false;
  }
  if (!twi_read_regs(imu::kAdxlAddr, imu::kAdxlDevId, &id, 1) || id != imu::kAdxlId) {
    return false;
  }
  return twi_write_reg(imu::kItgAddr, imu::kItgPwrMgm, imu::kItgClkPllX) &&
         twi_write_reg(imu::kItgAddr, imu::kItgSmplrtDiv, imu::kItgDiv200Hz) &&
         twi_write_reg(imu::kItgAddr, imu::kItgDlpfFs, imu::kItgDlpfFs2000Hz42) &&
         twi_write_reg(imu::kAdxlAddr, imu::kAdxlBwRate, imu::kAdxlRate200Hz) &&
         twi_write_reg(imu::kAdxlAddr, imu::kAdxlDataFormat, imu::kAdxlFullRes16g) &&
         twi_write_reg(imu::kAdxlAddr, imu::kAdxlPowerCtl, imu::kAdxlMeasure);
}

bool imu_read(int16_t* raw6) {
  uint8_t g[6], a[6];
  if (!twi_read_regs(imu::kItgAddr, imu::kItgGyroXoutH, g, 6) ||
      !twi_read_regs(imu::kAdxlAddr, imu::kAdxlDataX0, a, 6)) {
    return false;
  }
  imu::decode_raw(g, a, raw6);
  return true;
}

}  // namespace

ISR(ADC_vect) {
  const uint16_t raw = ADC;
  const bool sweep_done = g_adc.on_conversion(raw);
  if (sweep_done) g_sweep_ready = true;
  adc_select(g_adc.current_pin());
  if (sweep_done && g_adc_paced) {
    g_adc_idle = true;
    return;
  }
  ADCSRA |= (1 << ADSC);
}

ISR(TIMER1_COMPA_vect) { g_ticks = static_cast<uint16_t>(g_ticks + 1); }

ISR(USART0_RX_vect) {
  const uint8_t b = UDR0;
  const uint8_t next = static_cast<uint8_t>((g_rx_head + 1) & (kRxSize - 1));
  if (next != g_rx_tail) {  // full: drop (the host only sends single-byte commands)
    g_rx[g_rx_head] = b;
    g_rx_head = next;
  }
}

ISR(USART0_UDRE_vect) {
  if (g_tx_head == g_tx_tail) {
    UCSR0B &= static_cast<uint8_t>(~(1 << UDRIE0));
    return;
  }
  UDR0 = g_tx[g_tx_tail];
  g_tx_tail = static_cast<uint8_t>((g_tx_tail + 1) & (kTxSize - 1));
}

int main() {
  wdt_enable(WDTO_250MS);
  uart_init();
  // Timer1, CTC, prescaler 64: 16 MHz / 64 / 250 = 1 kHz.
  TCCR1A = 0;
  TCCR1B = (1 << WGM12) | (1 << CS11) | (1 << CS10);
  OCR1A = 249;
  TIMSK1 = (1 << OCIE1A);
  // TWI at 400 kHz: TWBR = (16 MHz / 400 kHz - 16) / 2.
  TWSR = 0;
  TWBR = 12;
  // ADC: enable, interrupt, prescaler 128; the first conversion starts the chain.
  adc_select(g_adc.current_pin());
  ADCSRA = (1 << ADEN) | (1 << ADIE) | (1 << ADPS2) | (1 << ADPS1) | (1 << ADPS0);
  sei();
  ADCSRA |= (1 << ADSC);

  set_sleep_mode(SLEEP_MODE_IDLE);
  BoardProtocol proto(kChannels, kFramePeriodTicks);
  uint16_t counts[kMaxChannels] = {};
  int16_t imu_raw[kImuValues] = {};
  bool imu_ok = imu_init();
  uint16_t last_imu = 0;
  uint16_t last_imu_try = 0;
  uint16_t sweep_for = 0;  // the frame tick the last paced sweep was started for
  uint8_t out[kBoardTxBytes];
  for (;;) {
    wdt_reset();
    uint8_t b;
    while (uart_read(b)) uart_write(out, proto.on_host_byte(b, counts, out));
    if (g_sweep_ready) {
      ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
        const uint16_t* s = g_adc.snapshot();
        for (uint8_t i = 0; i < kChannels; ++i) counts[i] = s[i];
        g_sweep_ready = false;
      }
    }
    uint16_t now;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { now = g_ticks; }
    // The IMU at 200 Hz (its output rate), not every loop pass. A chip that stops answering
    // is initialised again at once, then once a second (a loose cable, a sensor board
    // plugged in late): no IMU frames meanwhile.
    if (imu_ok) {
      if (proto.streaming() && static_cast<uint16_t>(now - last_imu) >= 5) {
        last_imu = now;
        if (!imu_read(imu_raw)) {
          imu_ok = imu_init();
          last_imu_try = now;
        }
      }
    } else if (static_cast<uint16_t>(now - last_imu_try) >= kImuRetryTicks) {
      last_imu_try = now;
      imu_ok = imu_init();
    }
    uart_write(out, proto.on_tick(now, counts, imu_ok ? imu_raw : 0, out));
    // The next sweep: at once in legacy mode; while streaming, kSweepLeadTicks before the
    // frame it is for.
    g_adc_paced = proto.streaming();
    if (g_adc_idle) {
      const uint16_t frame_tick = static_cast<uint16_t>(now + proto.ticks_to_next_frame(now));
      if (!proto.streaming() ||
          (proto.ticks_to_next_frame(now) <= kSweepLeadTicks && frame_tick != sweep_for)) {
        sweep_for = frame_tick;  // one sweep per frame
        g_adc_idle = false;
        ADCSRA |= (1 << ADSC);
      }
    }
    // Idle until the next interrupt, unless one came during this pass (a tick, a byte, a
    // sweep): checked with interrupts off, and `sei` lets one more instruction (the sleep)
    // run before any interrupt, so none can slip in between the check and the sleep.
    cli();
    if (g_ticks == now && g_rx_head == g_rx_tail && !g_sweep_ready) {
      sleep_enable();
      sei();
      sleep_cpu();
      sleep_disable();
    }
    sei();
  }
}
