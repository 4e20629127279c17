// The ARCOS image: the P3-DX-SH server on UART0, sensors and actuators over the injection link on UART1.
#include "firmware/core/arcos/server.hpp"
#include "firmware/ports/board.hpp"
#include "firmware/ports/inject/injection_link.hpp"
#include "firmware/ports/inject/sim_relay.hpp"

int main() {
  using namespace wmaze::firmware;
  board::init();
  // On a board without the motor/sonar drivers the simulator (or a test) closes the loop over UART1.
  // Static, so the linker counts them against the RAM budget instead of hiding them in the stack.
  static inject::InjectionLink devices(board::link_uart());
  // SIM_SET_POSE / SIM_RESET / SIM_STAT go to the simulator, the true pose for SIMSTAT comes back.
  static inject::SimRelay relay(board::link_uart());
  devices.set_listener(&relay);
  static arcos::Server server({board::client_uart(), devices, devices, devices}, arcos::kP3dxIdentity, &relay);
  wmaze::hal::Clock& clock = board::clock();
  for (;;) {
    const std::uint32_t now = clock.now_ms();
    devices.poll(now);
    server.tick(now);
    devices.poll(now);  // send the wheel command of this step at once
    // Sleep until SysTick or a UART interrupt; one tick per millisecond is all the cores need.
    while (clock.now_ms() == now) clock.idle();
  }
}
