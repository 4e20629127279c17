// lm3s6965 devices: ADC0 (IR levels), QEI0/QEI1 (wheel encoders), PWM generator 1 + direction lines (motors),
// Timer1 + an edge interrupt (sonar time of flight); the pins are in docs/firmware.md.
#include <array>
#include <atomic>
#include <cstdint>

#include "firmware/ports/cortex_m/cortex_m.hpp"
#include "firmware/ports/devices.hpp"
#include "firmware/ports/hw/conversions.hpp"
#include "firmware/ports/lm3s6965/registers.hpp"

namespace wmaze::firmware::board::devices {
namespace {

using cortex_m::reg;
namespace r = lm3s6965;

void clocks_settle() {
  for (int i = 0; i < 3; ++i) static_cast<void>(static_cast<std::uint32_t>(reg(r::kSysctlRcgc2)));
}

// ADC0 sequencer 0, one step per trigger, triggered by Timer0 at 1 kHz; the interrupt stores the sample and
// moves the step to the next of the four channels, so each channel is converted every 4 ms.
class AdcIn final : public hal::AnalogIn {
 public:
  static constexpr std::uint8_t kChannels = 4;
  static constexpr std::uint32_t kTriggerHz = 1000;

  void setup() {
    reg(r::kAdcActss) = 0;
    reg(r::kAdcSspri) = 0x3210;
    reg(r::kAdcEmux) = r::kAdcEmuxTimer;  // sequencer 0: timer trigger
    reg(r::adc_ssmux(0)) = 0;
    reg(r::adc_ssctl(0)) = r::kAdcSsctlEnd0 | r::kAdcSsctlIe0;
    reg(r::kAdcIsc) = 0xF;
    reg(r::kAdcIm) = 1u << 0;
    reg(r::kAdcActss) = 1u << 0;
    cortex_m::nvic_enable(r::kIrqAdcSs0);
    const std::uintptr_t t0 = r::timer(0);
    reg(t0 + r::kTimerCtl) = 0;
    reg(t0 + r::kTimerCfg) = r::kTimerCfg32;
    reg(t0 + r::kTimerTamr) = r::kTimerTamrPeriodic;
    reg(t0 + r::kTimerTailr) = r::kCoreHz / kTriggerHz - 1u;
    reg(t0 + r::kTimerCtl) = r::kTimerCtlTaote | r::kTimerCtlTaen;
  }

  void on_irq() {
    reg(r::kAdcIsc) = 1u << 0;
    std::uint32_t sample = 0;
    bool got = false;
    while ((reg(r::adc_ssfstat(0)) & r::kAdcFifoEmpty) == 0) {
      sample = reg(r::adc_ssfifo(0)) & 0x3FFu;
      got = true;
    }
    if (!got) return;
    latest_[step_].store(static_cast<std::uint16_t>(sample), std::memory_order_relaxed);
    step_ = static_cast<std::uint8_t>((step_ + 1u) % kChannels);
    // The sequencer is reprogrammed while disabled, between two triggers.
    reg(r::kAdcActss) = 0;
    reg(r::adc_ssmux(0)) = step_;
    reg(r::kAdcActss) = 1u << 0;
  }

 private:
  std::uint8_t do_channels() const override { return kChannels; }
  std::uint8_t do_read(std::uint8_t channel) override {
    return channel < kChannels ? hw::adc_level(latest_[channel].load(std::memory_order_relaxed), 10) : 0;
  }
  // Each sample stands alone (nothing is published through it): relaxed lock-free atomics, a plain STRH/LDRH.
  std::array<std::atomic<std::uint16_t>, kChannels> latest_{};
  std::uint8_t step_ = 0;  // the ISR's alone
};

// QEI0 (left: PhA0 PC4, PhB0 PC6) and QEI1 (right: PhA1 PE3, PhB1 PE2), all four edges counted, 32-bit
// position with MAXPOS = 2^32 - 1, so the position register is the accumulated count itself. The right
// encoder has its phases swapped: it is mounted mirrored, and forward must count up on both.
class QeiEncoders final : public hal::Encoders {
 public:
  void setup() {
    reg(r::kGpioC + r::kGpioAfsel) |= (1u << 4) | (1u << 6);
    reg(r::kGpioC + r::kGpioDen) |= (1u << 4) | (1u << 6);
    reg(r::kGpioE + r::kGpioAfsel) |= (1u << 2) | (1u << 3);
    reg(r::kGpioE + r::kGpioDen) |= (1u << 2) | (1u << 3);
    setup_one(r::kQei0, 0);
    setup_one(r::kQei1, r::kQeiCtlSwap);
  }

 private:
  static void setup_one(std::uintptr_t qei, std::uint32_t extra) {
    reg(qei + r::kQeiCtl) = 0;
    reg(qei + r::kQeiMaxpos) = 0xFFFFFFFFu;
    reg(qei + r::kQeiPos) = 0;
    reg(qei + r::kQeiCtl) = r::kQeiCtlEnable | r::kQeiCtlCapmode | extra;
  }
  hal::EncoderCounts do_counts() const override {
    return {static_cast<std::int32_t>(reg(r::kQei0 + r::kQeiPos)), static_cast<std::int32_t>(reg(r::kQei1 + r::kQeiPos))};
  }
};

// PWM2 (PB0, left) and PWM3 (PB1, right) from generator 1 at 20 kHz, counting down: high from LOAD to the
// compare value, so the compare is LOAD - on-time. Direction: PD0 (left), PD1 (right), high = reverse.
// Disabled or zero duty: the output is switched off (held low), the motor coasts.
class PwmDrive final : public hal::Drive {
 public:
  static constexpr std::uint32_t kPeriodCounts = r::kCoreHz / 20'000;  // 2500

  void setup() {
    reg(r::kSysctlRcc) &= ~r::kRccUsePwmDiv;  // PWM clock = system clock
    reg(r::kGpioB + r::kGpioAfsel) |= 0x3u;
    reg(r::kGpioB + r::kGpioDen) |= 0x3u;
    reg(r::kGpioD + r::kGpioDir) |= 0x3u;
    reg(r::kGpioD + r::kGpioDen) |= 0x3u;
    reg(r::gpio_data(r::kGpioD, 0x3u)) = 0;
    const std::uintptr_t g = r::pwm_gen(1);
    reg(r::kPwmEnable) = 0;
    reg(g + r::kPwmGenCtl) = 0;
    reg(g + r::kPwmGenLoad) = kPeriodCounts - 1u;
    reg(g + r::kPwmGenCmpa) = kPeriodCounts - 1u;
    reg(g + r::kPwmGenCmpb) = kPeriodCounts - 1u;
    reg(g + r::kPwmGenGena) = r::kPwmGenaHighLoadLowCmpa;
    reg(g + r::kPwmGenGenb) = r::kPwmGenbHighLoadLowCmpb;
    reg(g + r::kPwmGenCtl) = 1u;  // enable, count-down mode
  }

 private:
  void do_enable(bool on) override {
    enabled_ = on;
    apply();
  }
  void do_command(hal::WheelSpeeds speeds) override {
    speeds_ = speeds;
    apply();
  }
  hal::DriveStatus do_status() const override { return {}; }  // no stall, bumper or battery sensing wired

  void apply() {
    const hw::MotorDuty left = hw::motor_duty(enabled_ ? speeds_.left_mm_s : 0, kFullScaleMmS, kPeriodCounts);
    const hw::MotorDuty right = hw::motor_duty(enabled_ ? speeds_.right_mm_s : 0, kFullScaleMmS, kPeriodCounts);
    const std::uintptr_t g = r::pwm_gen(1);
    reg(g + r::kPwmGenCmpa) = kPeriodCounts - 1u - left.on_counts;
    reg(g + r::kPwmGenCmpb) = kPeriodCounts - 1u - right.on_counts;
    reg(r::gpio_data(r::kGpioD, 0x3u)) = (left.reverse ? 1u : 0u) | (right.reverse ? 2u : 0u);
    reg(r::kPwmEnable) = (left.on_counts > 0 ? 1u << 2 : 0u) | (right.on_counts > 0 ? 1u << 3 : 0u);
  }

  bool enabled_ = false;
  hal::WheelSpeeds speeds_{};
};

// Sonar: disc select on PB2-PB5, INIT (fire) on PD4, ECHO on PD5 (rising edge interrupt). Timer1 runs one-shot
// for the round trip of the maximum range; the echo interrupt latches how far it has counted down. (The
// GPTM's own edge-time capture is 16-bit without a prescaler: 1.3 ms at 50 MHz, 22 cm of range.)
class TimedSonar final : public hal::Sonar {
 public:
  static constexpr std::uint32_t kTimeoutCounts = hw::echo_timeout_us(kSonarMaxRangeMm) * (r::kCoreHz / 1'000'000u);
  static constexpr std::uint32_t kSelectMask = 0xFu << 2, kInit = 1u << 4, kEcho = 1u << 5;

  void setup() {
    reg(r::kGpioB + r::kGpioDir) |= kSelectMask;
    reg(r::kGpioB + r::kGpioDen) |= kSelectMask;
    reg(r::kGpioD + r::kGpioDir) = (reg(r::kGpioD + r::kGpioDir) | kInit) & ~kEcho;
    reg(r::kGpioD + r::kGpioDen) |= kInit | kEcho;
    reg(r::gpio_data(r::kGpioD, kInit)) = 0;
    reg(r::kGpioD + r::kGpioIs) &= ~kEcho;   // edge
    reg(r::kGpioD + r::kGpioIbe) &= ~kEcho;  // one edge
    reg(r::kGpioD + r::kGpioIev) |= kEcho;   // rising
    reg(r::kGpioD + r::kGpioIcr) = kEcho;
    reg(r::kGpioD + r::kGpioIm) |= kEcho;
    const std::uintptr_t t1 = r::timer(1);
    reg(t1 + r::kTimerCtl) = 0;
    reg(t1 + r::kTimerCfg) = r::kTimerCfg32;
    reg(t1 + r::kTimerTamr) = r::kTimerTamrOneShot;
    reg(t1 + r::kTimerTailr) = kTimeoutCounts;
    cortex_m::nvic_enable(r::kIrqGpioD);
  }

  void on_echo_irq() {
    reg(r::kGpioD + r::kGpioIcr) = kEcho;
    if (!listening_.load(std::memory_order_relaxed) || echoed_.load(std::memory_order_relaxed)) return;
    const std::uintptr_t t1 = r::timer(1);
    if ((reg(t1 + r::kTimerRis) & r::kTimerTatoris) != 0) return;  // after the timeout: out of range, ignored
    remaining_counts_.store(reg(t1 + r::kTimerTar), std::memory_order_relaxed);
    std::atomic_signal_fence(std::memory_order_release);  // the count is in place before the flag says so
    echoed_.store(true, std::memory_order_relaxed);
  }

 private:
  std::uint8_t do_discs() const override { return kSonarDiscs; }

  void do_fire(std::uint8_t disc) override {
    // The echo interrupt cannot come between the flags and the registers that arm it (the critical section's
    // barriers also keep the compiler from moving the flags' stores past it).
    const cortex_m::CriticalSection lock;
    const std::uintptr_t t1 = r::timer(1);
    reg(r::gpio_data(r::kGpioD, kInit)) = 0;  // abandon the previous ping
    reg(t1 + r::kTimerCtl) = 0;
    listening_.store(false, std::memory_order_relaxed);
    if (disc >= kSonarDiscs) return;
    disc_ = disc;
    reg(r::gpio_data(r::kGpioB, kSelectMask)) = static_cast<std::uint32_t>(disc) << 2;
    echoed_.store(false, std::memory_order_relaxed);
    reg(t1 + r::kTimerIcr) = r::kTimerTatoris;
    reg(t1 + r::kTimerTailr) = kTimeoutCounts;
    listening_.store(true, std::memory_order_relaxed);
    reg(t1 + r::kTimerCtl) = r::kTimerCtlTaen;
    reg(r::gpio_data(r::kGpioD, kInit)) = kInit;
  }

  bool do_collect(hal::SonarEcho& out) override {
    if (!listening_.load(std::memory_order_relaxed)) return false;
    std::uint16_t range_mm = 0;
    if (echoed_.load(std::memory_order_relaxed)) {
      std::atomic_signal_fence(std::memory_order_acquire);  // the count is read after the flag that published it
      const std::uint32_t remaining = remaining_counts_.load(std::memory_order_relaxed);
      const std::uint32_t elapsed = remaining > kTimeoutCounts ? 0 : kTimeoutCounts - remaining;
      range_mm = hw::echo_range_mm(elapsed / (r::kCoreHz / 1'000'000u), kSonarMaxRangeMm);
    } else if ((reg(r::timer(1) + r::kTimerRis) & r::kTimerTatoris) != 0) {
      range_mm = kSonarMaxRangeMm;  // nothing echoed within the range
    } else {
      return false;
    }
    listening_.store(false, std::memory_order_relaxed);
    reg(r::gpio_data(r::kGpioD, kInit)) = 0;
    out = {disc_, range_mm};
    return true;
  }

  // Shared with the echo ISR: lock-free atomics (an interrupt is a signal handler to the memory model), ordered by
  // signal fences, which is all a single core needs (see cortex_m::RingBuffer).
  std::atomic<bool> listening_{false};
  std::atomic<bool> echoed_{false};
  std::atomic<std::uint32_t> remaining_counts_{0};
  std::uint8_t disc_ = 0;
};

AdcIn adc;
QeiEncoders qei;
PwmDrive pwm;
TimedSonar sonar_ring;

}  // namespace

hal::Drive& start_drive() {
  reg(r::kSysctlRcgc0) |= 1u << 20;                   // PWM
  reg(r::kSysctlRcgc2) |= (1u << 1) | (1u << 3);      // GPIOB, GPIOD
  clocks_settle();
  pwm.setup();
  return pwm;
}

hal::Encoders& start_encoders() {
  reg(r::kSysctlRcgc1) |= (1u << 8) | (1u << 9);      // QEI0, QEI1
  reg(r::kSysctlRcgc2) |= (1u << 2) | (1u << 4);      // GPIOC, GPIOE
  clocks_settle();
  qei.setup();
  return qei;
}

hal::Sonar& start_sonar() {
  reg(r::kSysctlRcgc1) |= 1u << 17;                   // TIMER1
  reg(r::kSysctlRcgc2) |= (1u << 1) | (1u << 3);      // GPIOB, GPIOD
  clocks_settle();
  sonar_ring.setup();
  return sonar_ring;
}

hal::AnalogIn& start_analog_in() {
  // ADC at 250 ksps (MAXADCSPD = 1), TIMER0 as its trigger; ADC0-ADC3 are dedicated analog pins.
  reg(r::kSysctlRcgc0) = (reg(r::kSysctlRcgc0) & ~(0x3u << 8)) | (1u << 16) | (0x1u << 8);
  reg(r::kSysctlRcgc1) |= 1u << 16;
  clocks_settle();
  adc.setup();
  return adc;
}

}  // namespace wmaze::firmware::board::devices

extern "C" {
void GPIOPortD_Handler() { wmaze::firmware::board::devices::sonar_ring.on_echo_irq(); }
void ADC0Seq0_Handler() { wmaze::firmware::board::devices::adc.on_irq(); }
}
