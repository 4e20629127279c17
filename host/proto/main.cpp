// wmaze-proto: decode ARCOS captures (hex, stdin or a serial device) into JSON lines, or encode a frame.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <iostream>  // std::cin: the conform prompt
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "capture.hpp"
#include "cli/output.hpp"
#include "cli/number_options.hpp"
#include "cli/parse.hpp"
#include "cli/version.hpp"
#include "conform.hpp"
#include "encode.hpp"
#include "hex.hpp"
#include "io/serial_port.hpp"
#include "packet_json.hpp"
#include "sniff.hpp"
#include "wmaze/protocol/protocol.hpp"

namespace {

using wmaze::proto::CaptureDecoder;
using wmaze::proto::Direction;
using wmaze::proto::Json;
using wmaze::proto::UsageError;

constexpr int kUsageExit = 2;

struct StopNow {};

// Reads fd until end of input; a silence of gap_ms inside a frame ends that frame (ARIA allows 100 ms).
void pump(int fd, CaptureDecoder& decoder, int gap_ms, std::size_t max_events) {
  std::vector<std::uint8_t> buf(4096);
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    std::fflush(stdout);  // what is decoded shows before we wait, without a write per line
    const int ready = ::poll(&p, 1, decoder.idle() || gap_ms <= 0 ? -1 : gap_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    if (ready == 0) {
      decoder.finish();
      continue;
    }
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // end of file, or EIO when a pty's other side closes
    decoder.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)));
    if (max_events > 0 && decoder.events() >= max_events) return;
  }
  decoder.finish();
}

std::string hex_out(const std::vector<std::uint8_t>& bytes, bool spaced) {
  std::string s = wmaze::proto::to_hex(bytes);
  if (!spaced) return s;
  std::string out;
  for (std::size_t i = 0; i < s.size(); i += 2) {
    if (i > 0) out += ' ';
    out += s.substr(i, 2);
  }
  return out;
}

bool ask_to_move(const std::string& target) {
  if (!::isatty(STDIN_FILENO)) return false;
  std::fprintf(stderr,
               "wmaze-proto conform: the moving checks drive the robot on %s (about 0.3 m forward, turns in place, up "
               "to 0.2 m/s; the watchdog check lets it run 2 s without commands).\nClear 1 m around it and keep the "
               "e-stop at hand. Run them? [y/N] ",
               target.c_str());
  std::fflush(stderr);
  std::string answer;
  std::getline(std::cin, answer);
  return answer == "y" || answer == "Y" || answer == "yes";
}

int run_conform(wmaze::proto::ConformOptions o, bool json, bool yes, bool ir, bool arcos, const std::string& trace_path) {
  if (!wmaze::io::is_tcp_endpoint(o.target) && !wmaze::io::is_supported_baud(o.baud))
    throw UsageError("conform --baud: " + wmaze::io::unsupported_baud(std::to_string(o.baud)));
  o.suite = ir ? wmaze::proto::Suite::kIr : arcos ? wmaze::proto::Suite::kArcos : wmaze::proto::Suite::kAuto;
  if (!o.safe && !yes) {
    // Asked when the suite gets there: only a Pioneer that answered and opened is ever asked about.
    const bool terminal = ::isatty(STDIN_FILENO) != 0;
    o.declined = terminal ? "moving checks declined on the terminal"
                          : "moving checks need --yes (no terminal to confirm them on)";
    o.confirm_motion = [terminal, target = o.target] {
      if (!terminal) {
        std::fprintf(stderr, "wmaze-proto conform: no terminal to confirm the moving checks on: skipped (give --yes "
                             "to run them, or --safe)\n");
        return false;
      }
      return ask_to_move(target);
    };
  }
  std::unique_ptr<std::ofstream> trace;
  if (!trace_path.empty()) {
    trace = std::make_unique<std::ofstream>(trace_path);
    if (!*trace) throw UsageError("conform --trace " + trace_path + ": cannot write: " + std::strerror(errno));
    o.trace = [&trace](const Json& j) { *trace << j.dump() << '\n'; };
  }
  if (!json) {
    std::printf("wmaze-proto conform %s%s\n", o.target.c_str(), o.safe ? " (--safe)" : "");
    std::fflush(stdout);
    o.on_result = [](const wmaze::proto::CheckResult& c) {
      std::fputs(wmaze::proto::format_check(c).c_str(), stdout);
      std::fflush(stdout);
    };
  }
  const wmaze::proto::ConformReport report = wmaze::proto::run_conformance(o);
  if (json) {
    wmaze::cli::print_json(wmaze::proto::report_json(report));
  } else {
    if (!report.name.empty())
      std::printf("identity: %s, %s, %s\n", report.name.c_str(), report.robot_class.c_str(), report.subclass.c_str());
    std::fputs(wmaze::proto::format_summary(report).c_str(), stdout);
  }
  return report.failed() ? 1 : 0;
}

// Each subcommand: its options (bound by CLI11, so they live in main) and the code that runs it.
struct DecodeCommand {
  CLI::App* app = nullptr;
  std::vector<std::string> hex_words;
  std::string device;
  int baud = 9600;
  std::string from = "auto";
  int gap_ms = 100;
  std::size_t max_events = 0;
  bool summary = false;
};

struct EncodeCommand {
  CLI::App* app = nullptr;
  std::string name;
  std::vector<std::string> args;
  std::string from = "host";
  bool player = false, with_nul = false, spaced = false;
};

struct LayoutCommand {
  CLI::App* app = nullptr;
  std::string name;
};

struct ConformCommand {
  CLI::App* app = nullptr;
  wmaze::proto::ConformOptions options;
  bool json = false, yes = false, ir = false, arcos = false;
  std::string trace;
};

struct SniffCommand {
  CLI::App* app = nullptr;
  wmaze::proto::SniffOptions options;
};

void add_decode(CLI::App& app, DecodeCommand& d) {
  d.app = app.add_subcommand(
      "decode", "Decode frames into one JSON object per line: hex on the command line, raw bytes from stdin ('-' or "
                "no argument), or a serial device. Rejected spans (garbage, bad header/count/checksum, truncated) "
                "are printed too, with their reason and bytes.");
  d.app->add_option("hex", d.hex_words, "Bytes in hex, spaces optional (e.g. FAFB060B1B64006F1B); '-' reads stdin");
  d.app->add_option("--device", d.device, "Read raw bytes from this serial device (termios raw mode)");
  d.app->add_option("--baud", d.baud, "Baud rate for --device (9600, 19200, 38400, 57600 or 115200, as the host)")
      ->capture_default_str();
  d.app->add_option("--from", d.from, std::string("Sender of the bytes: robot, host or auto. ") +
                                          wmaze::proto::direction_help())
      ->check(CLI::IsMember({"robot", "host", "auto"}))
      ->capture_default_str();
  d.app->add_option("--gap-ms", d.gap_ms,
                    "stdin/device: a silence this long inside a frame reports it truncated (0: never)")
      ->check(wmaze::cli::range(0, 3600000))
      ->capture_default_str();
  d.app->add_option("--max-events", d.max_events, "stdin/device: stop after this many frames+spans (0: no limit)");
  d.app->add_flag("--summary", d.summary, "Finish with a {\"summary\":...} line of the decoder's counters");
}

void add_encode(CLI::App& app, EncodeCommand& e) {
  e.app = app.add_subcommand(
      "encode", "Print one frame in hex. Host commands: NAME [ARGS] (e.g. VEL -100, VEL2 LEFT RIGHT, "
                "SIM_SET_POSE X Y TH, POLLING text). Robot packets (--from robot): NAME field=value... "
                "(SIP, CONFIG, SYNC2, ENCODER, SIMSTAT, SERAUX, IRSTATUS, IRPLATFORM, IRCONFIG).");
  e.app->add_option("name", e.name, "Command or packet name (case-insensitive)")->required();
  e.app->add_option("args", e.args, "Arguments (host) or field=value words (robot)");
  e.app->add_option("--from", e.from, "host (a command) or robot (a server packet)")
      ->check(CLI::IsMember({"robot", "host"}))
      ->capture_default_str();
  e.app->add_flag("--player", e.player, "VEL2 as Player sends it (0x3B + raw bytes) instead of ARIA's signed int");
  e.app->add_flag("--nul", e.with_nul, "Append a NUL after string arguments, as ARIA's comStr does");
  e.app->add_flag("--spaced", e.spaced, "Print bytes separated by spaces");
  e.app->allow_extras(false);
  e.app->prefix_command(false);
}

void add_layout(CLI::App& app, LayoutCommand& l) {
  l.app = app.add_subcommand(
      "layout", "Print a robot packet's field table as JSON lines: name, byte offset in the frame (null after a "
                "string or the sonar pairs), wire type, unit");
  l.app->add_option("name", l.name, "SIP, CONFIG, SYNC2, ENCODER, SIMSTAT, IRSTATUS, IRPLATFORM, IRCONFIG")
      ->required();
}

void add_conform(CLI::App& app, ConformCommand& c) {
  c.app = app.add_subcommand(
      "conform", "Run the ARCOS server conformance suite (or the IR board's) against a target and report PASS, FAIL or "
                 "DEVIATES per check, then a summary (docs/conformance.md). Exit code 0: no check failed; 1: a check "
                 "failed; 2: bad usage or the target cannot be opened.");
  c.app->add_option("target", c.options.target, "Serial device (/dev/ttyUSB0), pty path, or tcp:HOST:PORT (MobileSim: tcp:localhost:8101)")
      ->required();
  c.app->add_option("--baud", c.options.baud, "Baud rate of a serial device")->capture_default_str();
  c.app->add_flag("--safe", c.options.safe,
                  "Send only commands that do not move the robot (first contact with real hardware)");
  c.app->add_flag("--yes", c.yes, "Run the moving checks without asking on the terminal");
  auto* ir_flag = c.app->add_flag("--ir", c.ir, "Run the IR board suite (default: chosen by the SYNC2 class, IRBoard)");
  c.app->add_flag("--arcos", c.arcos, "Run the ARCOS suite whatever the SYNC2 class says")->excludes(ir_flag);
  c.app->add_option("--time-scale", c.options.time_scale,
                    "The target's clock runs this many times real time (wmaze-sim --speed N); timing checks scale by it")
      ->check(wmaze::cli::range(0.1, 100.0))
      ->capture_default_str();
  c.app->add_option("--repeats", c.options.repeats, "Measurement windows a timing check may use before it fails")
      ->check(wmaze::cli::range(1, 10))
      ->capture_default_str();
  c.app->add_flag("--json", c.json, "Print the report as one JSON object instead of text");
  c.app->add_option("--trace", c.trace, "Write every byte both ways to this file as JSON lines (as sniff prints them)");
}

void add_sniff(CLI::App& app, SniffCommand& s) {
  s.app = app.add_subcommand(
      "sniff", "Sit between a client and a device: make a pty for the client (--link), open the device (serial, pty "
               "or tcp:HOST:PORT), forward bytes unchanged both ways and print every frame and rejected span of both "
               "directions as JSON lines with a time stamp (t, seconds) and a direction (dir). Stops on SIGINT/SIGTERM.");
  wmaze::proto::SniffOptions& o = s.options;
  s.app->add_option("device", o.device, "The device the client would open: serial device, pty path or tcp:HOST:PORT")
      ->required();
  s.app->add_option("--link", o.link, "Path of the symlink to the new pty the client opens instead")->required();
  s.app->add_option("--baud", o.baud, "Baud rate of a serial device")->capture_default_str();
  s.app->add_option("--gap-ms", o.gap_ms, "A silence this long inside a frame reports it truncated (0: never)")
      ->check(wmaze::cli::range(0, 3600000))
      ->capture_default_str();
  s.app->add_option("--max-events", o.max_events, "Stop after this many frames+spans (0: no limit)");
  s.app->add_option("--duration", o.duration_s, "Stop after this many seconds (0: no limit)")
      ->check(wmaze::cli::range(0.0, 1e6));
  s.app->add_flag("--summary", o.summary, "Finish with a {\"summary\":...} line of both decoders' counters");
}

int run_commands() {
  for (const auto& info : wmaze::protocol::command_table()) {
    Json j;
    j["id"] = info.number;
    j["name"] = info.name;
    if (info.wait_name != nullptr) j["wait_name"] = info.wait_name;
    j["arg"] = wmaze::protocol::arg_kind_name(info.arg);
    if (*info.unit != '\0') j["unit"] = info.unit;
    j["meaning"] = info.meaning;
    std::printf("%s\n", j.dump().c_str());
  }
  return 0;
}

int run_encode(const EncodeCommand& e) {
  const auto bytes = e.from == "robot" ? wmaze::proto::encode_robot_words(e.name, e.args)
                                       : wmaze::proto::encode_command_words(e.name, e.args, {e.player, e.with_nul});
  std::printf("%s\n", hex_out(bytes, e.spaced).c_str());
  return 0;
}

int run_decode(const DecodeCommand& d) {
  const Direction direction = d.from == "robot" ? Direction::kRobot : d.from == "host" ? Direction::kHost : Direction::kAuto;
  CaptureDecoder decoder(direction, [](const Json& j) { std::printf("%s\n", j.dump().c_str()); });
  const bool from_stdin = d.hex_words.empty() || (d.hex_words.size() == 1 && d.hex_words[0] == "-");
  if (!d.device.empty()) {
    if (!d.hex_words.empty()) throw UsageError("decode: give either hex bytes or --device, not both");
    // The same serial port as the host's (raw 8N1 at --baud, or tcp:HOST:PORT), read here by poll().
    asio::io_context io;
    wmaze::io::SerialPort port(io);
    try {
      port.open(d.device, static_cast<unsigned>(d.baud));
    } catch (const wmaze::io::IoError& e) {
      throw UsageError(std::string("decode --device ") + e.what());
    }
    pump(port.native_handle(), decoder, d.gap_ms, d.max_events);
  } else if (from_stdin) {
    pump(STDIN_FILENO, decoder, d.gap_ms, d.max_events);
  } else {
    const auto bytes = wmaze::proto::parse_hex(d.hex_words, "decode");
    decoder.feed(bytes);
    decoder.finish();
  }
  if (d.summary) std::printf("%s\n", Json{{"summary", wmaze::proto::counters_json(decoder.counters())}}.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmaze-proto - read and write the ARCOS framed serial protocol (Pioneer and IR board links)"};
  app.require_subcommand(1, 1);
  app.set_version_flag("--version", wmaze::cli::version_line("wmaze-proto"));
  DecodeCommand decode;
  EncodeCommand encode;
  LayoutCommand layout;
  ConformCommand conform;
  SniffCommand sniff;
  add_decode(app, decode);
  add_encode(app, encode);
  auto* commands = app.add_subcommand("commands", "List every command number, name, argument and unit as JSON lines");
  add_layout(app, layout);
  add_conform(app, conform);
  add_sniff(app, sniff);
  wmaze::cli::check_numbers(app);
  if (const auto code = wmaze::cli::parse_or_exit(app, argc, argv)) return *code;

  try {
    if (*conform.app) return run_conform(conform.options, conform.json, conform.yes, conform.ir, conform.arcos, conform.trace);
    if (*sniff.app) {
      std::signal(SIGPIPE, SIG_IGN);
      return wmaze::proto::run_sniff(sniff.options, [](const Json& j) {
        std::printf("%s\n", j.dump().c_str());
        std::fflush(stdout);
      });
    }
    if (*commands) return run_commands();
    if (*layout.app) {
      for (const auto& row : wmaze::proto::layout_rows(layout.name)) std::printf("%s\n", row.dump().c_str());
      return 0;
    }
    if (*encode.app) return run_encode(encode);
    return run_decode(decode);
  } catch (const wmaze::io::IoError& e) {
    std::fprintf(stderr, "wmaze-proto: %s\n", e.what());
    return kUsageExit;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "wmaze-proto: %s\n", e.what());
    return kUsageExit;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmaze-proto: %s\n", e.what());
    return 1;
  }
}
