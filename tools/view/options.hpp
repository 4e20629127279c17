// What a program that serves a view says on its command line and on stderr: the check of a --view [HOST:]PORT,
// the warning for an address beyond this machine, the URL, and what the server did.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "server.hpp"

namespace wmaze::view {

// CLI11's check of [HOST:]PORT (parse_endpoint's message when it is not one).
[[nodiscard]] CLI::Validator endpoint_check();

// On stderr: "PROGRAM: warning: OPTION TEXT listens beyond this machine: whoever reaches it REACH" when the address
// is not this machine's, then "PROGRAM: live view at URL (Foxglove: ws://...)".
void announce(const std::string& program, const std::string& option, const std::string& text, const Endpoint& at,
              const Server& server, const std::string& reach);

// On stderr: "PROGRAM: view served N page(s), M Foxglove client(s); ..."
void print_stats(const std::string& program, const Server& server);

}  // namespace wmaze::view
