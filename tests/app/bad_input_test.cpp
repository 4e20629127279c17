// Bad input refused where it enters, for every program: exit code 2 and a message naming the option and the cause.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/local/stream_protocol.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include "codecs/codecs.hpp"
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace {

namespace fs = std::filesystem;

using wmaze::test::Ran;

Ran run(const std::string& program, const std::string& args) {
  return wmaze::test::run_command(program + " " + args + " 2>&1 </dev/null");
}

Ran wmaze(const std::string& args) { return run(WMAZE_PROGRAM, args); }

bool says(const Ran& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wmaze-bad-input-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Every option of a command whose --help type is `type` (FLOAT, INT, UINT), e.g. "--alpha".
std::vector<std::string> options_of_type(const std::string& program, const std::string& command, const std::string& type) {
  const Ran help = run(program, command + " --help");
  std::vector<std::string> names;
  const std::regex row("(--[a-z0-9-]+)(?: [A-Z0-9_]+)? " + type + "(?:[:= ]|$)");
  std::istringstream lines(help.output);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) names.push_back(m[1]);
  }
  return names;
}

// The subcommands of wmaze and those of their own, as "train", "vision calibrate".
std::vector<std::string> wmaze_commands() {
  std::vector<std::string> out;
  const std::regex row("^  ([a-z][a-z-]*)  ");
  std::function<void(const std::string&)> walk = [&](const std::string& prefix) {
    const Ran help = wmaze(prefix + " --help");
    bool in_subcommands = false;
    std::istringstream lines(help.output);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("Subcommands:", 0) == 0) {
        in_subcommands = true;
        continue;
      }
      std::smatch m;
      if (in_subcommands && std::regex_search(line, m, row)) {
        const std::string sub = prefix.empty() ? std::string(m[1]) : prefix + " " + std::string(m[1]);
        out.push_back(sub);
        walk(sub);
      }
    }
  };
  walk("");
  return out;
}

TEST(BadInput, nan_and_inf_are_refused_on_every_number_option_of_wmaze) {
  const std::vector<std::string> commands = wmaze_commands();
  ASSERT_GE(commands.size(), 8U);
  int checked = 0;
  for (const std::string& command : commands) {
    for (const std::string& option : options_of_type(WMAZE_PROGRAM, command, "FLOAT")) {
      // nan on every option; inf and -inf, which take the same path, on the first one.
      for (const char* bad : {"nan", "inf", "-inf"}) {
        const Ran r = wmaze(command + " " + option + " " + bad);
        EXPECT_EQ(r.code, 2) << command << ' ' << option << ' ' << bad << ": " << r.output;
        EXPECT_TRUE(says(r, option + ": \"" + bad + "\" is not a finite number")) << r.output;
        if (checked > 0) break;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 20);  // alpha, mu, goal-reward, fov, square-mm, avoid-trigger... on every command that has them
}

TEST(BadInput, negative_numbers_are_refused_for_unsigned_options_not_wrapped) {
  int checked = 0;
  for (const std::string& command : wmaze_commands()) {
    for (const std::string& option : options_of_type(WMAZE_PROGRAM, command, "UINT")) {
      const Ran r = wmaze(command + " " + option + " -1");
      EXPECT_EQ(r.code, 2) << command << ' ' << option << ": " << r.output;
      EXPECT_TRUE(says(r, option + ": \"-1\" is negative: want a whole number from 0 to 18446744073709551615")) << r.output;
      ++checked;
    }
  }
  EXPECT_GE(checked, 5);  // the seeds
  const Ran huge = wmaze("train --seed 18446744073709551616");
  EXPECT_EQ(huge.code, 2);
  EXPECT_TRUE(says(huge, "does not fit")) << huge.output;
}

TEST(BadInput, whole_number_options_refuse_fractions_and_read_0100_as_a_hundred) {
  const Ran r = wmaze("train --trials 1.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(says(r, "--trials: \"1.5\" is not a whole number")) << r.output;
  // 0100 is a hundred, over --som-size's 64; CLI11 alone reads it as octal 64 and takes it.
  const Ran octal = wmaze("train --som-size 0100");
  EXPECT_EQ(octal.code, 2);
  EXPECT_TRUE(says(octal, "--som-size: must be in [1, 64], got 100")) << octal.output;
}

TEST(BadInput, the_sweep_grid_reads_numbers_as_the_options_do) {
  const Ran r = wmaze("sweep --no-cache --grid mu=1,nan");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(says(r, "mu: \"nan\" is not a finite number")) << r.output;
  const Ran seed = wmaze("sweep --no-cache --grid seed=-1");
  EXPECT_EQ(seed.code, 2);
  EXPECT_TRUE(says(seed, "seed: \"-1\" is negative")) << seed.output;
  const Ran mu = wmaze("train --mu 1e6");
  EXPECT_EQ(mu.code, 2);
  const Ran grid_mu = wmaze("sweep --no-cache --grid mu=1e6");
  EXPECT_EQ(grid_mu.code, 2);
  // One range, whichever way the parameter comes in.
  const std::string range = mu.output.substr(mu.output.find("must be in"), mu.output.find(", got") - mu.output.find("must be in"));
  EXPECT_TRUE(says(grid_mu, range)) << mu.output << grid_mu.output;
}

TEST(BadInput, field_of_view_must_lie_between_0_and_180_degrees) {
  const fs::path dir = scratch("fov");
  const fs::path image = dir / "frame.png";
  ASSERT_TRUE(wmaze::codecs::imwrite(image.string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 120, 200))));
  for (const char* fov : {"0", "180", "1e9", "-5"}) {
    const Ran r = wmaze("vision --no-overlay --fov " + std::string(fov) + " " + image.string());
    EXPECT_EQ(r.code, 2) << fov;
    EXPECT_TRUE(says(r, "--fov: must be in (0, 180), got " + std::string(fov))) << r.output;
  }
  EXPECT_EQ(wmaze("vision --no-overlay --fov 60 " + image.string()).code, 0);
  fs::remove_all(dir);
}

TEST(BadInput, an_image_one_pixel_tall_is_refused_not_a_crash) {
  const fs::path dir = scratch("one-row");
  const fs::path image = dir / "row.png";
  ASSERT_TRUE(wmaze::codecs::imwrite(image.string(), cv::Mat(1, 640, CV_8UC3, cv::Scalar(0, 0, 255))));
  const Ran r = wmaze("vision --no-overlay --fov 60 " + image.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(says(r, image.string() + ": 640 x 1 is too small")) << r.output;
  const fs::path two = dir / "two.png";
  ASSERT_TRUE(wmaze::codecs::imwrite(two.string(), cv::Mat(2, 640, CV_8UC3, cv::Scalar(0, 0, 255))));
  EXPECT_EQ(wmaze("vision --no-overlay --fov 60 " + two.string()).code, 0);
  fs::remove_all(dir);
}

TEST(BadInput, an_image_over_8192_px_is_refused_and_the_limit_is_in_the_help) {
  const fs::path dir = scratch("big");
  for (const char* ext : {".png", ".jpg", ".bmp"}) {
    const fs::path image = dir / (std::string("wide") + ext);
    ASSERT_TRUE(wmaze::codecs::imwrite(image.string(), cv::Mat(2, 8193, CV_8UC3, cv::Scalar(10, 20, 30))));
    const Ran r = wmaze("vision --no-overlay --fov 60 " + image.string());
    EXPECT_EQ(r.code, 2) << ext;
    EXPECT_TRUE(says(r, image.string() + ": 8193 x 2 is larger than 8192 x 8192 px")) << r.output;
  }
  EXPECT_TRUE(says(wmaze("vision --help"), "8192 x 8192"));
  fs::remove_all(dir);
}

TEST(BadInput, unreadable_images_and_calibrations_name_the_file_in_our_words) {
  const fs::path dir = scratch("unreadable");
  const fs::path image = dir / "frame.png";
  ASSERT_TRUE(wmaze::codecs::imwrite(image.string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 120, 200))));
  const fs::path cut = dir / "cut.png";
  {
    std::ifstream in(image, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, 60);
  }
  const Ran r = wmaze("vision --no-overlay --fov 60 " + cut.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(says(r, "wmaze: " + cut.string() + ": cannot be read as an image")) << r.output;
  EXPECT_FALSE(says(r, "OpenCV(")) << r.output;
  EXPECT_FALSE(says(r, "[ WARN")) << r.output;
  const fs::path yml = dir / "broken.yml";
  std::ofstream(yml) << "%YAML:1.0\nfoo: [1,\n";
  const Ran cal = wmaze("vision --no-overlay " + image.string() + " --calibration " + yml.string());
  EXPECT_EQ(cal.code, 2);
  EXPECT_TRUE(says(cal, yml.string() + ": not an OpenCV FileStorage file")) << cal.output;
  EXPECT_FALSE(says(cal, "OpenCV(")) << cal.output;
  EXPECT_FALSE(says(cal, ".cpp")) << cal.output;
  fs::remove_all(dir);
}

// A camera socket that takes connections (and never answers), so `wmaze run` gets as far as the serial devices.
struct ListeningCamera {
  explicit ListeningCamera(const fs::path& path)
      : acceptor(io, asio::local::stream_protocol::endpoint(path.string())) {}
  asio::io_context io;
  asio::local::stream_protocol::acceptor acceptor;
};

TEST(BadInput, a_refused_tcp_connection_says_why_and_exits_2) {
  // A port nobody listens on: bind one, note it, close it.
  asio::io_context io;
  asio::ip::tcp::acceptor acceptor(io, asio::ip::tcp::endpoint(asio::ip::address_v4::loopback(), 0));
  const unsigned short port = acceptor.local_endpoint().port();
  acceptor.close();
  const fs::path dir = scratch("tcp");
  const ListeningCamera camera(dir / "camera.sock");
  const std::string pioneer = "tcp:127.0.0.1:" + std::to_string(port);
  const Ran r = wmaze("run --no-cache --pioneer " + pioneer + " --ir " + (dir / "ir").string() + " --camera sim:" +
                      (dir / "camera.sock").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(says(r, pioneer + ": cannot connect: Connection refused")) << r.output;
  EXPECT_FALSE(says(r, "Success")) << r.output;
  fs::remove_all(dir);
}

TEST(BadInput, an_unsupported_baud_rate_is_refused_with_the_supported_ones) {
  const Ran r = wmaze("run --pioneer /dev/null --ir /dev/null --camera sim:/nowhere --baud 12345");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(says(r, "--baud: 12345 is not a supported baud rate (supported: 9600 19200 38400 57600 115200")) << r.output;
  const Ran proto = run(WMAZE_PROTO_PROGRAM, "decode --device /dev/null --baud 12345");
  EXPECT_EQ(proto.code, 2);
  EXPECT_TRUE(says(proto, "12345 is not a supported baud rate (supported: 9600 19200 38400 57600 115200")) << proto.output;
}

TEST(BadInput, a_device_that_cannot_be_opened_exits_2) {
  const fs::path dir = scratch("device");
  const ListeningCamera camera(dir / "camera.sock");
  const Ran r = wmaze("run --no-cache --pioneer " + (dir / "no-such-tty").string() + " --ir " + (dir / "ir").string() +
                      " --camera sim:" + (dir / "camera.sock").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(says(r, (dir / "no-such-tty").string() + ": cannot open serial device: No such file or directory")) << r.output;
  fs::remove_all(dir);
}

// A port that opens but has nothing behind it that answers (a pty whose other end stays silent): the device
// cannot be brought up, so the run exits 2 before any episode, with the step that failed, and writes no folder.
TEST(BadInput, a_port_with_no_device_answering_exits_2_before_the_run) {
  const fs::path dir = scratch("silent");
  const ListeningCamera camera(dir / "camera.sock");
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string silent = ::ptsname(master);
  const Ran r = wmaze("run --no-cache --pioneer " + silent + " --ir " + (dir / "ir").string() + " --camera sim:" +
                      (dir / "camera.sock").string() + " --out " + (dir / "run").string());
  ::close(master);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(says(r, "pioneer " + silent + ": no answer to SYNC0 after 6 tries")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "run")) << r.output;
  fs::remove_all(dir);
}

TEST(BadInput, wmaze_sim_refuses_fault_rates_outside_0_to_1_and_bad_numbers) {
  const fs::path dir = scratch("sim");
  const std::string link = " --link-dir " + (dir / "links").string();
  struct Case {
    std::string args, says;
  };
  for (const Case& c : std::vector<Case>{
           {"--fault pioneer:corrupt=1.5", "--fault pioneer:corrupt=1.5: corrupt: must be in [0, 1], got 1.5"},
           {"--fault pioneer:corrupt=-0.1", "--fault pioneer:corrupt=-0.1: corrupt: must be in [0, 1], got -0.1"},
           {"--fault ir:drop=nan", "--fault ir:drop=nan: drop: \"nan\" is not a finite number"},
           {"--fault ir:delay_ms=2.5", "--fault ir:delay_ms=2.5: delay_ms: \"2.5\" is not a whole number"},
           {"--slip nan", "--slip: \"nan\" is not a finite number"},
           {"--seed -1", "--seed: \"-1\" is negative"},
           {"--speed inf", "--speed inf: want 1, a factor N > 0, or max"},
           {"--tcp 70000", "--tcp: must be in [1, 65535], got 70000"},
           {"--view 70000", "--view: port: must be in [0, 65535], got 70000"},
           // An address this machine does not have: refused before any pty is made.
           {"--view 192.0.2.1:0", "--view 192.0.2.1:0: cannot listen there"},
       }) {
    const Ran r = run(WMAZE_SIM_PROGRAM, c.args + link);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
    EXPECT_TRUE(says(r, c.says)) << c.args << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "links" / "pioneer"));
  fs::remove_all(dir);
}

TEST(BadInput, wmaze_proto_refuses_negative_counts_and_nan) {
  const Ran events = run(WMAZE_PROTO_PROGRAM, "decode --max-events -1 FAFB03000000");
  EXPECT_EQ(events.code, 2);
  EXPECT_TRUE(says(events, "--max-events: \"-1\" is negative")) << events.output;
  const Ran gap = run(WMAZE_PROTO_PROGRAM, "decode --gap-ms nan FA");
  EXPECT_EQ(gap.code, 2);
  EXPECT_TRUE(says(gap, "--gap-ms: \"nan\" is not a number")) << gap.output;
}

}  // namespace
