// stm32f1 devices: ADC1 regular sequence + DMA (IR levels), TIM3/TIM4 encoder mode (wheels), TIM2 PWM +
// direction lines (motors), TIM1 input capture (sonar time of flight); the pins are in docs/firmware.md.
#include <array>
#include <cstdint>

#include "firmware/ports/cortex_m/cortex_m.hpp"
#include "firmware/ports/devices.hpp"
#include "firmware/ports/hw/conversions.hpp"
#include "firmware/ports/stm32f1/registers.hpp"

namespace wmaze::firmware::stm32f1 {

void pin_mode(std::uintptr_t port, unsigned pin, std::uint32_t mode) {
  const std::uintptr_t cr = port + (pin < 8 ? kGpioCrl : kGpioCrh);
  const unsigned shift = 4u * (pin % 8u);
  cortex_m::reg(cr) = (cortex_m::reg(cr) & ~(0xFu << shift)) | (mode << shift);
}

}  // namespace wmaze::firmware::stm32f1

namespace wmaze::firmware::board::devices {
namespace {

using cortex_m::reg;
namespace s = stm32f1;

// ADC1 converts IN4 (PA4), IN5 (PA5), IN8 (PB0), IN9 (PB1) as one regular sequence, continuously (scan +
// continuous, 239.5-cycle samples: about 85 us per sequence at 12 MHz), and DMA1 channel 1 copies each
// sequence into `latest_` in circular mode, so a read is a memory load.
class AdcIn final : public hal::AnalogIn {
 public:
  static constexpr std::uint8_t kChannels = 4;
  static constexpr std::array<std::uint32_t, kChannels> kInputs = {4, 5, 8, 9};

  void setup() {
    s::pin_mode(s::kGpioA, 4, s::kPinAnalog);
    s::pin_mode(s::kGpioA, 5, s::kPinAnalog);
    s::pin_mode(s::kGpioB, 0, s::kPinAnalog);
    s::pin_mode(s::kGpioB, 1, s::kPinAnalog);
    reg(s::kRccCfgr) &= ~s::kCfgrAdcpreMask;  // 24 MHz / 2 = 12 MHz (F100 maximum)
    reg(s::kDmaCcr1) = 0;
    reg(s::kDmaCpar1) = static_cast<std::uint32_t>(s::kAdcDr);
    reg(s::kDmaCmar1) = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(latest_.data()));
    reg(s::kDmaCndtr1) = kChannels;
    reg(s::kDmaCcr1) = s::kDmaCcrMinc | s::kDmaCcrCirc | s::kDmaCcrPsize16 | s::kDmaCcrMsize16 | s::kDmaCcrEn;
    std::uint32_t smpr2 = 0;
    std::uint32_t sqr3 = 0;
    for (std::size_t i = 0; i < kChannels; ++i) {
      smpr2 |= 0x7u << (3u * kInputs[i]);
      sqr3 |= kInputs[i] << (5u * i);
    }
    reg(s::kAdcSmpr2) = smpr2;
    reg(s::kAdcSqr3) = sqr3;
    reg(s::kAdcSqr1) = (kChannels - 1u) << 20;  // L = 3: four conversions
    reg(s::kAdcCr1) = s::kAdcCr1Scan;
    reg(s::kAdcCr2) = s::kAdcCr2Adon;  // power up, then calibrate (bounded waits: emulators do not finish)
    for (int i = 0; i < 100; ++i) __asm volatile("nop");  // tSTAB, about 1 us
    reg(s::kAdcCr2) = s::kAdcCr2Adon | s::kAdcCr2Rstcal;
    for (std::uint32_t i = 0; i < 1000u && (reg(s::kAdcCr2) & s::kAdcCr2Rstcal) != 0; ++i) {
    }
    reg(s::kAdcCr2) = s::kAdcCr2Adon | s::kAdcCr2Cal;
    for (std::uint32_t i = 0; i < 1000u && (reg(s::kAdcCr2) & s::kAdcCr2Cal) != 0; ++i) {
    }
    const std::uint32_t run = s::kAdcCr2Adon | s::kAdcCr2Cont | s::kAdcCr2Dma | s::kAdcCr2ExtselSwstart | s::kAdcCr2Exttrig;
    reg(s::kAdcCr2) = run;
    reg(s::kAdcCr2) = run | s::kAdcCr2Swstart;
  }

 private:
  std::uint8_t do_channels() const override { return kChannels; }
  std::uint8_t do_read(std::uint8_t channel) override {
    return channel < kChannels ? hw::adc_level(latest_[channel], 12) : 0;
  }
  // volatile, not atomic: the DMA controller writes it, no code of ours, and each read must be a fresh load.
  std::array<volatile std::uint16_t, kChannels> latest_{};
};

// TIM3 (left: PA6 CH1, PA7 CH2) and TIM4 (right: PB6, PB7) in encoder mode 3 (all four edges), 16-bit,
// widened to 32 bits at every read (the cores read every millisecond; 32767 counts per read is far above any
// wheel speed). The right encoder's TI2 is inverted: it is mounted mirrored, forward counts up on both.
class TimerEncoders final : public hal::Encoders {
 public:
  void setup() {
    s::pin_mode(s::kGpioA, 6, s::kPinFloating);
    s::pin_mode(s::kGpioA, 7, s::kPinFloating);
    s::pin_mode(s::kGpioB, 6, s::kPinFloating);
    s::pin_mode(s::kGpioB, 7, s::kPinFloating);
    setup_one(s::kTim3, 0);
    setup_one(s::kTim4, s::kTimCcerCc2p);
    left_ = hw::Counter16Extender(static_cast<std::uint16_t>(reg(s::kTim3 + s::kTimCnt)));
    right_ = hw::Counter16Extender(static_cast<std::uint16_t>(reg(s::kTim4 + s::kTimCnt)));
  }

 private:
  static void setup_one(std::uintptr_t tim, std::uint32_t ccer) {
    reg(tim + s::kTimCr1) = 0;
    reg(tim + s::kTimSmcr) = s::kTimSmcrEncoderMode3;
    reg(tim + s::kTimCcmr1) = s::kTimCcmr1BothInputsFiltered;
    reg(tim + s::kTimCcer) = ccer;
    reg(tim + s::kTimArr) = 0xFFFF;
    reg(tim + s::kTimCr1) = s::kTimCr1Cen;
  }
  hal::EncoderCounts do_counts() const override {
    return {left_.update(static_cast<std::uint16_t>(reg(s::kTim3 + s::kTimCnt))),
            right_.update(static_cast<std::uint16_t>(reg(s::kTim4 + s::kTimCnt)))};
  }
  mutable hw::Counter16Extender left_;
  mutable hw::Counter16Extender right_;
};

// TIM2 CH1 (PA0, left) and CH2 (PA1, right), PWM mode 1 at 20 kHz (ARR 1199); direction PB8 (left), PB9
// (right), high = reverse. Disabled or zero duty: compare 0, output low, the motor coasts.
class PwmDrive final : public hal::Drive {
 public:
  static constexpr std::uint32_t kPeriodCounts = s::kCoreHz / 20'000;  // 1200

  void setup() {
    s::pin_mode(s::kGpioA, 0, s::kPinAltOutput2MHz);
    s::pin_mode(s::kGpioA, 1, s::kPinAltOutput2MHz);
    s::pin_mode(s::kGpioB, 8, s::kPinOutput2MHz);
    s::pin_mode(s::kGpioB, 9, s::kPinOutput2MHz);
    reg(s::kGpioB + s::kGpioBsrr) = (1u << (8 + 16)) | (1u << (9 + 16));
    reg(s::kTim2 + s::kTimCr1) = 0;
    reg(s::kTim2 + s::kTimPsc) = 0;
    reg(s::kTim2 + s::kTimArr) = kPeriodCounts - 1u;
    reg(s::kTim2 + s::kTimCcr1) = 0;
    reg(s::kTim2 + s::kTimCcr2) = 0;
    reg(s::kTim2 + s::kTimCcmr1) = s::kTimCcmr1Pwm1Both;
    reg(s::kTim2 + s::kTimCcer) = s::kTimCcerCc1e | s::kTimCcerCc2e;
    reg(s::kTim2 + s::kTimEgr) = s::kTimEgrUg;  // load the preloaded registers
    reg(s::kTim2 + s::kTimCr1) = s::kTimCr1Arpe | s::kTimCr1Cen;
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
    reg(s::kTim2 + s::kTimCcr1) = left.on_counts;
    reg(s::kTim2 + s::kTimCcr2) = right.on_counts;
    reg(s::kGpioB + s::kGpioBsrr) = (left.reverse ? 1u << 8 : 1u << (8 + 16)) | (right.reverse ? 1u << 9 : 1u << (9 + 16));
  }

  bool enabled_ = false;
  hal::WheelSpeeds speeds_{};
};

// Sonar: disc select PB12-PB15, INIT (fire) PB10, ECHO on PA8 = TIM1 CH1 input capture (rising edge). TIM1
// counts microseconds from the fire (prescaler 24), so CCR1 is the echo time itself; 16 bits span 65 ms, past
// the 29 ms round trip of the maximum range.
class CaptureSonar final : public hal::Sonar {
 public:
  static constexpr std::uint32_t kTimeoutUs = hw::echo_timeout_us(kSonarMaxRangeMm);

  void setup() {
    for (unsigned pin = 12; pin < 16; ++pin) s::pin_mode(s::kGpioB, pin, s::kPinOutput2MHz);
    s::pin_mode(s::kGpioB, 10, s::kPinOutput2MHz);
    s::pin_mode(s::kGpioA, 8, s::kPinFloating);
    reg(s::kGpioB + s::kGpioBsrr) = 1u << (10 + 16);
    reg(s::kTim1 + s::kTimCr1) = 0;
    reg(s::kTim1 + s::kTimPsc) = s::kCoreHz / 1'000'000u - 1u;
    reg(s::kTim1 + s::kTimArr) = 0xFFFF;
    reg(s::kTim1 + s::kTimCcmr1) = s::kTimCcmr1Ic1Filtered;
    reg(s::kTim1 + s::kTimCcer) = s::kTimCcerCc1e;  // capture on the rising edge
    reg(s::kTim1 + s::kTimEgr) = s::kTimEgrUg;     // load the prescaler
  }

 private:
  std::uint8_t do_discs() const override { return kSonarDiscs; }

  void do_fire(std::uint8_t disc) override {
    reg(s::kGpioB + s::kGpioBsrr) = 1u << (10 + 16);  // abandon the previous ping
    reg(s::kTim1 + s::kTimCr1) = 0;
    listening_ = false;
    if (disc >= kSonarDiscs) return;
    disc_ = disc;
    const std::uint32_t select = static_cast<std::uint32_t>(disc) << 12;
    reg(s::kGpioB + s::kGpioBsrr) = select | ((~select & (0xFu << 12)) << 16);
    reg(s::kTim1 + s::kTimCnt) = 0;
    reg(s::kTim1 + s::kTimSr) = 0;
    listening_ = true;
    reg(s::kTim1 + s::kTimCr1) = s::kTimCr1Cen;
    reg(s::kGpioB + s::kGpioBsrr) = 1u << 10;
  }

  bool do_collect(hal::SonarEcho& out) override {
    if (!listening_) return false;
    const std::uint32_t sr = reg(s::kTim1 + s::kTimSr);
    std::uint16_t range_mm = 0;
    if ((sr & s::kTimSrCc1if) != 0) {
      range_mm = hw::echo_range_mm(reg(s::kTim1 + s::kTimCcr1) & 0xFFFFu, kSonarMaxRangeMm);
    } else if ((sr & s::kTimSrUif) != 0 || reg(s::kTim1 + s::kTimCnt) >= kTimeoutUs) {
      range_mm = kSonarMaxRangeMm;  // nothing echoed within the range
    } else {
      return false;
    }
    listening_ = false;
    reg(s::kTim1 + s::kTimCr1) = 0;
    reg(s::kGpioB + s::kGpioBsrr) = 1u << (10 + 16);
    out = {disc_, range_mm};
    return true;
  }

  bool listening_ = false;
  std::uint8_t disc_ = 0;
};

AdcIn adc;
TimerEncoders timer_encoders;
PwmDrive pwm;
CaptureSonar sonar_ring;

}  // namespace

hal::Drive& start_drive() {
  reg(s::kRccApb2enr) |= s::kApb2Gpioa | s::kApb2Gpiob;
  reg(s::kRccApb1enr) |= s::kApb1Tim2;
  pwm.setup();
  return pwm;
}

hal::Encoders& start_encoders() {
  reg(s::kRccApb2enr) |= s::kApb2Gpioa | s::kApb2Gpiob;
  reg(s::kRccApb1enr) |= s::kApb1Tim3 | s::kApb1Tim4;
  timer_encoders.setup();
  return timer_encoders;
}

hal::Sonar& start_sonar() {
  reg(s::kRccApb2enr) |= s::kApb2Gpioa | s::kApb2Gpiob | s::kApb2Tim1;
  sonar_ring.setup();
  return sonar_ring;
}

hal::AnalogIn& start_analog_in() {
  reg(s::kRccAhbenr) |= s::kAhbDma1;
  reg(s::kRccApb2enr) |= s::kApb2Gpioa | s::kApb2Gpiob | s::kApb2Adc1;
  adc.setup();
  return adc;
}

}  // namespace wmaze::firmware::board::devices
