// cortex_m board start-up shared by the boards: the UART buffer sizes, the tail of init() (both UARTs on, their
// interrupts, SysTick, the bytes that came early) and the vector table built from the board's (IRQ, handler) list.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/ports/cortex_m/cortex_m.hpp"

// The images' UART buffers (an image may set its own with -D).
#ifndef WMAZE_UART0_RX_BYTES
#define WMAZE_UART0_RX_BYTES 128
#endif
#ifndef WMAZE_UART0_TX_BYTES
#define WMAZE_UART0_TX_BYTES 256
#endif
#ifndef WMAZE_UART1_RX_BYTES
#define WMAZE_UART1_RX_BYTES 128
#endif
#ifndef WMAZE_UART1_TX_BYTES
#define WMAZE_UART1_TX_BYTES 64
#endif

extern "C" {
[[noreturn]] void Reset_Handler();    // startup.cpp
[[noreturn]] void Default_Handler();  // startup.cpp
extern std::uint32_t _estack;         // the linker script
void SysTick_Handler();               // the board's
}

namespace wmaze::firmware::cortex_m {

// Once the board's clock, peripheral clocks and pins are set: both UARTs (BufferedUarts over the board's register
// classes) and their interrupts on, SysTick at 1 kHz, then interrupts on.
template <typename ClientUart, typename LinkUart>
void start_uarts(ClientUart& client, unsigned client_irq, LinkUart& link, unsigned link_irq, std::uint32_t core_hz) {
  ClientUart::Registers::setup();
  LinkUart::Registers::setup();
  nvic_enable(client_irq);
  nvic_enable(link_irq);
  systick_start(core_hz);
  // Bytes may have arrived before the interrupts were on (a simulator that talks first): take them now, or a
  // held byte with its interrupt already acknowledged would block the receiver for good.
  client.on_irq();
  link.on_irq();
  enable_irq();
}

using Handler = void (*)();

struct IrqHandler {
  unsigned irq;
  Handler handler;
};

// The ARMv7-M vector table: the initial stack, the 15 core exceptions, then IrqCount device interrupts.
template <std::size_t IrqCount>
struct VectorTable {
  void* stack;
  Handler core[15];
  Handler irq[IrqCount];
};

// Reset, the faults and SysTick for the core; the given device handlers, Default_Handler for every other IRQ.
template <std::size_t IrqCount, std::size_t N>
constexpr VectorTable<IrqCount> vector_table(const IrqHandler (&handlers)[N]) {
  VectorTable<IrqCount> v{&_estack,
                          {Reset_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
                           Default_Handler, nullptr, nullptr, nullptr, nullptr, Default_Handler, Default_Handler,
                           nullptr, Default_Handler, SysTick_Handler},
                          {}};
  for (Handler& h : v.irq) h = Default_Handler;
  for (const IrqHandler& h : handlers) v.irq[h.irq] = h.handler;
  return v;
}

}  // namespace wmaze::firmware::cortex_m
