// The --view check and the lines a serving program prints.
#include "options.hpp"

#include <cstdio>
#include <stdexcept>

namespace wmaze::view {

CLI::Validator endpoint_check() {
  return CLI::Validator(
      [](std::string& text) {
        try {
          (void)parse_endpoint("port", text);
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      "[HOST:]PORT");
}

void announce(const std::string& program, const std::string& option, const std::string& text, const Endpoint& at,
              const Server& server, const std::string& reach) {
  if (!is_loopback(at.host)) {
    std::fprintf(stderr, "%s: warning: %s %s listens beyond this machine: whoever reaches it %s\n", program.c_str(),
                 option.c_str(), text.c_str(), reach.c_str());
  }
  std::fprintf(stderr, "%s: live view at %s (Foxglove: ws://%s)\n", program.c_str(), server.url().c_str(),
               server.url().substr(7).c_str());
  std::fflush(stderr);
}

void print_stats(const std::string& program, const Server& server) {
  const ServerStats s = server.stats();
  std::fprintf(stderr,
               "%s: view served %lld page(s), %lld Foxglove client(s); %lld frame(s) sent, %lld skipped for slow "
               "clients; %lld client(s) dropped, %lld connection(s) refused\n",
               program.c_str(), static_cast<long long>(s.pages), static_cast<long long>(s.foxglove),
               static_cast<long long>(s.frames_sent), static_cast<long long>(s.frames_skipped),
               static_cast<long long>(s.dropped), static_cast<long long>(s.refused));
}

}  // namespace wmaze::view
