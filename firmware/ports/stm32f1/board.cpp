// stm32f1 port: STM32F100 (STM32VLDISCOVERY, QEMU stm32vldiscovery) and STM32F103: 24 MHz, USART1/USART2 9600 8N1.
#include <cstdint>

#include "firmware/ports/board.hpp"
#include "firmware/ports/cortex_m/board_start.hpp"
#include "firmware/ports/cortex_m/buffered_uart.hpp"
#include "firmware/ports/cortex_m/cortex_m.hpp"
#include "firmware/ports/cortex_m/systick_clock.hpp"

namespace wmaze::firmware::board {
namespace {

using cortex_m::reg;

// 24 MHz: the STM32F100's maximum, reached from HSI alone (HSI/2 x 6), so no crystal is needed.
constexpr std::uint32_t kCoreHz = 24'000'000;
constexpr std::uint32_t kBaud = 9600;

constexpr std::uintptr_t kRccCr = 0x40021000;
constexpr std::uintptr_t kRccCfgr = 0x40021004;
constexpr std::uintptr_t kRccApb2enr = 0x40021018;
constexpr std::uintptr_t kRccApb1enr = 0x4002101C;
constexpr std::uintptr_t kGpioACrl = 0x40010800;
constexpr std::uintptr_t kGpioACrh = 0x40010804;

// The F1 USART; TXE raises the interrupt while TXEIE is set, RXNE while RXNEIE is set.
template <std::uintptr_t Base>
struct Stm32Usart {
  static constexpr std::uintptr_t kSr = Base + 0x00, kDr = Base + 0x04, kBrr = Base + 0x08, kCr1 = Base + 0x0C;
  static constexpr std::uint32_t kRxne = 1u << 5, kTxe = 1u << 7, kUe = 1u << 13, kTe = 1u << 3, kRe = 1u << 2,
                                 kRxneie = 1u << 5, kTxeie = 1u << 7;

  static void setup() {
    reg(kBrr) = (kCoreHz + kBaud / 2u) / kBaud;  // both buses run at the core clock
    reg(kCr1) = kUe | kTe | kRe | kRxneie;
  }
  static bool rx_ready() { return (reg(kSr) & kRxne) != 0; }
  static std::uint8_t rx_byte() { return static_cast<std::uint8_t>(reg(kDr) & 0xFFu); }
  static bool tx_ready() { return (reg(kSr) & kTxe) != 0; }
  static void tx_byte(std::uint8_t b) { reg(kDr) = b; }
  static void tx_interrupt(bool on) { reg(kCr1) = on ? (kUe | kTe | kRe | kRxneie | kTxeie) : (kUe | kTe | kRe | kRxneie); }
};

using Usart1 = Stm32Usart<0x40013800>;
using Usart2 = Stm32Usart<0x40004400>;
constexpr unsigned kUsart1Irq = 37;
constexpr unsigned kUsart2Irq = 38;

cortex_m::BufferedUart<Usart1, WMAZE_UART0_RX_BYTES, WMAZE_UART0_TX_BYTES> uart0;
cortex_m::BufferedUart<Usart2, WMAZE_UART1_RX_BYTES, WMAZE_UART1_TX_BYTES> uart1;
cortex_m::SysTickClock systick_clock;

void clock_setup() {
  // PLL from HSI/2 (4 MHz) x 6; waits are bounded (an emulator without an RCC model never reports ready).
  reg(kRccCfgr) = (reg(kRccCfgr) & ~((0xFu << 18) | (1u << 16))) | (0x4u << 18);
  reg(kRccCr) |= 1u << 24;  // PLLON
  for (std::uint32_t i = 0; i < 100000u && (reg(kRccCr) & (1u << 25)) == 0; ++i) {
  }
  reg(kRccCfgr) = (reg(kRccCfgr) & ~0x3u) | 0x2u;  // SW = PLL
}

}  // namespace

void init() {
  clock_setup();
  reg(kRccApb2enr) |= (1u << 0) | (1u << 2) | (1u << 14);  // AFIO, GPIOA, USART1
  reg(kRccApb1enr) |= 1u << 17;                            // USART2
  // PA9 = USART1 TX, PA2 = USART2 TX: alternate push-pull 50 MHz; PA10, PA3 = RX: floating inputs.
  reg(kGpioACrh) = (reg(kGpioACrh) & ~0xFF0u) | 0x4B0u;
  reg(kGpioACrl) = (reg(kGpioACrl) & ~0xFF00u) | 0x4B00u;
  cortex_m::start_uarts(uart0, kUsart1Irq, uart1, kUsart2Irq, kCoreHz);
}

hal::Uart& client_uart() { return uart0; }
hal::Uart& link_uart() { return uart1; }
hal::Clock& clock() { return systick_clock; }
const char* name() { return "stm32f1"; }

}  // namespace wmaze::firmware::board

extern "C" {
void SysTick_Handler() { wmaze::firmware::board::systick_clock.on_tick(); }
void USART1_IRQHandler() { wmaze::firmware::board::uart0.on_irq(); }
void USART2_IRQHandler() { wmaze::firmware::board::uart1.on_irq(); }
}

// Core exceptions, then device IRQs 0-38 (USART1 = 37, USART2 = 38); the image enables no other interrupt.
[[gnu::section(".vectors"), gnu::used]] constinit const wmaze::firmware::cortex_m::VectorTable<39> kVectors =
    wmaze::firmware::cortex_m::vector_table<39>({{37, USART1_IRQHandler}, {38, USART2_IRQHandler}});
