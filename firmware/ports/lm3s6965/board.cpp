// lm3s6965 port: Stellaris LM3S6965 (EK-LM3S6965, QEMU lm3s6965evb): 50 MHz PLL, UART0/UART1 at 9600 8N1, SysTick.
#include <cstdint>

#include "firmware/ports/board.hpp"
#include "firmware/ports/cortex_m/board_start.hpp"
#include "firmware/ports/cortex_m/buffered_uart.hpp"
#include "firmware/ports/cortex_m/cortex_m.hpp"
#include "firmware/ports/cortex_m/systick_clock.hpp"

namespace wmaze::firmware::board {
namespace {

using cortex_m::reg;

constexpr std::uint32_t kCoreHz = 50'000'000;
constexpr std::uint32_t kBaud = 9600;

// System control.
constexpr std::uintptr_t kSysctlRis = 0x400FE050;
constexpr std::uintptr_t kSysctlRcc = 0x400FE060;
constexpr std::uintptr_t kSysctlRcgc1 = 0x400FE104;
constexpr std::uintptr_t kSysctlRcgc2 = 0x400FE108;
// GPIO ports A (U0RX/U0TX on PA0/PA1) and D (U1RX/U1TX on PD2/PD3).
constexpr std::uintptr_t kGpioA = 0x40004000;
constexpr std::uintptr_t kGpioD = 0x40007000;
constexpr std::uintptr_t kGpioAfsel = 0x420;
constexpr std::uintptr_t kGpioDen = 0x51C;

// The Stellaris UART (PL011-like) registers, used without FIFOs so every byte raises the interrupt.
template <std::uintptr_t Base>
struct StellarisUart {
  static constexpr std::uintptr_t kDr = Base + 0x000, kFr = Base + 0x018, kIbrd = Base + 0x024, kFbrd = Base + 0x028,
                                  kLcrh = Base + 0x02C, kCtl = Base + 0x030, kIm = Base + 0x038, kIcr = Base + 0x044;
  static constexpr std::uint32_t kRxfe = 1u << 4, kTxff = 1u << 5, kRxim = 1u << 4, kTxim = 1u << 5;

  static void setup() {
    reg(kCtl) = 0;
    // 50 MHz / (16 * 9600) = 325.52: integer 325, fraction 0.52 * 64 = 33.
    const std::uint32_t div64 = (kCoreHz * 4u + kBaud / 2u) / kBaud;  // 64 * clock / (16 * baud)
    reg(kIbrd) = div64 >> 6;
    reg(kFbrd) = div64 & 0x3Fu;
    reg(kLcrh) = 0x3u << 5;  // 8 data bits, no parity, 1 stop, FIFOs off
    reg(kIcr) = 0x7FF & ~kRxim;  // never acknowledge a receive that nobody has read
    reg(kIm) = kRxim;
    reg(kCtl) = (1u << 9) | (1u << 8) | 1u;  // RXE, TXE, UARTEN
  }
  static bool rx_ready() { return (reg(kFr) & kRxfe) == 0; }
  static std::uint8_t rx_byte() { return static_cast<std::uint8_t>(reg(kDr) & 0xFFu); }
  static bool tx_ready() { return (reg(kFr) & kTxff) == 0; }
  static void tx_byte(std::uint8_t b) { reg(kDr) = b; }
  static void tx_interrupt(bool on) {
    reg(kIcr) = kTxim;
    reg(kIm) = on ? (kRxim | kTxim) : kRxim;
  }
};

using Uart0 = StellarisUart<0x4000C000>;
using Uart1 = StellarisUart<0x4000D000>;
constexpr unsigned kUart0Irq = 5;
constexpr unsigned kUart1Irq = 6;

// The port's peripherals are static objects: each stands for one piece of hardware the ISRs reach.
cortex_m::BufferedUart<Uart0, WMAZE_UART0_RX_BYTES, WMAZE_UART0_TX_BYTES> uart0;
cortex_m::BufferedUart<Uart1, WMAZE_UART1_RX_BYTES, WMAZE_UART1_TX_BYTES> uart1;
cortex_m::SysTickClock systick_clock;

void clock_setup() {
  // Main oscillator (8 MHz crystal on the EK board) -> PLL 400 MHz / 2 / SYSDIV 4 = 50 MHz.
  std::uint32_t rcc = reg(kSysctlRcc);
  rcc |= 1u << 11;                                                    // BYPASS while reconfiguring
  rcc &= ~(1u << 22);                                                 // USESYSDIV off
  reg(kSysctlRcc) = rcc;
  rcc &= ~((0xFu << 6) | (0x3u << 4) | 1u);                           // XTAL, OSCSRC, MOSCDIS
  rcc |= (0xEu << 6);                                                 // XTAL = 8 MHz, OSCSRC = main
  rcc &= ~(1u << 13);                                                 // PWRDN off: PLL on
  rcc = (rcc & ~(0xFu << 23)) | (3u << 23) | (1u << 22);              // SYSDIV /4, USESYSDIV
  reg(kSysctlRcc) = rcc;
  for (std::uint32_t i = 0; i < 100000u && (reg(kSysctlRis) & (1u << 6)) == 0; ++i) {
  }
  reg(kSysctlRcc) = rcc & ~(1u << 11);                                // use the PLL
}

}  // namespace

void init() {
  clock_setup();
  reg(kSysctlRcgc1) |= 0x3u;                 // UART0, UART1
  reg(kSysctlRcgc2) |= (1u << 0) | (1u << 3);  // GPIOA, GPIOD
  // A few cycles for the clocks to reach the peripherals before they are touched.
  for (int i = 0; i < 3; ++i) static_cast<void>(static_cast<std::uint32_t>(reg(kSysctlRcgc2)));
  reg(kGpioA + kGpioAfsel) |= 0x3u;
  reg(kGpioA + kGpioDen) |= 0x3u;
  reg(kGpioD + kGpioAfsel) |= 0xCu;
  reg(kGpioD + kGpioDen) |= 0xCu;
  cortex_m::start_uarts(uart0, kUart0Irq, uart1, kUart1Irq, kCoreHz);
}

hal::Uart& client_uart() { return uart0; }
hal::Uart& link_uart() { return uart1; }
hal::Clock& clock() { return systick_clock; }
const char* name() { return "lm3s6965"; }

}  // namespace wmaze::firmware::board

extern "C" {
void SysTick_Handler() { wmaze::firmware::board::systick_clock.on_tick(); }
void UART0_Handler() { wmaze::firmware::board::uart0.on_irq(); }
void UART1_Handler() { wmaze::firmware::board::uart1.on_irq(); }
// The device drivers (devices.cpp, the -hw images) define these; without them the defaults stop here.
[[gnu::weak]] void GPIOPortD_Handler() { Default_Handler(); }
[[gnu::weak]] void ADC0Seq0_Handler() { Default_Handler(); }
}

// Core exceptions, then device IRQs 0-14 (GPIO A-E 0-4, UART0 5, UART1 6, ADC0 sequencer 0 14).
[[gnu::section(".vectors"), gnu::used]] constinit const wmaze::firmware::cortex_m::VectorTable<15> kVectors =
    wmaze::firmware::cortex_m::vector_table<15>(
        {{3, GPIOPortD_Handler}, {5, UART0_Handler}, {6, UART1_Handler}, {14, ADC0Seq0_Handler}});
