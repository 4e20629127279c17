// Camera sources: --camera parsing, replay from files, frames from a function, the no-FireWire message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include "codecs/codecs.hpp"
#include <unistd.h>

#include "io/camera_source.hpp"
#include "io/dc1394_camera.hpp"
#include "io/file_camera.hpp"
#include "io/function_camera.hpp"
#include "io/stop_signal.hpp"

namespace wmaze::io {
namespace {

namespace fs = std::filesystem;

TEST(CameraSpec, the_three_kinds_parse_and_anything_else_is_refused) {
  EXPECT_EQ(parse_camera_spec("dc1394:0814436102632378").kind, CameraSpec::Kind::kDc1394);
  EXPECT_EQ(parse_camera_spec("dc1394:0814436102632378").argument, "0814436102632378");
  EXPECT_EQ(parse_camera_spec("dc1394:1").argument, "1");
  EXPECT_EQ(parse_camera_spec("dc1394").argument, "");
  EXPECT_EQ(parse_camera_spec("files:/tmp/run3").kind, CameraSpec::Kind::kFiles);
  EXPECT_EQ(parse_camera_spec("files:/tmp/run3").argument, "/tmp/run3");
  EXPECT_EQ(parse_camera_spec("sim:local").kind, CameraSpec::Kind::kSim);
  EXPECT_THROW((void)parse_camera_spec("usb:0"), CameraError);
  EXPECT_THROW((void)parse_camera_spec("dc1394:xyz"), CameraError);
  EXPECT_THROW((void)parse_camera_spec("dc1394:0123456789abcdef0"), CameraError);
  EXPECT_THROW((void)parse_camera_spec("files:"), CameraError);
  EXPECT_THROW((void)parse_camera_spec("sim:"), CameraError);
}

TEST(FileCamera, replays_a_folder_of_images_in_name_order_then_ends) {
  const fs::path dir = fs::temp_directory_path() / ("wmaze_camera_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (int i : {2, 0, 1}) {
    ASSERT_TRUE(wmaze::codecs::imwrite((dir / ("frame" + std::to_string(i) + ".png")).string(), cv::Mat(4, 6, CV_8UC3, cv::Scalar(i, i, i))));
  }
  std::ofstream(dir / "notes.txt") << "not an image";
  FileCamera cam(dir);
  EXPECT_EQ(cam.files().size(), 3U);
  cv::Mat f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(cam.grab(f));
    EXPECT_EQ(f.at<cv::Vec3b>(0, 0)[0], i);
  }
  EXPECT_FALSE(cam.grab(f));
  EXPECT_EQ(cam.frames(), 3);
  fs::remove_all(dir);
  EXPECT_THROW(FileCamera(dir / "missing"), CameraError);
}

TEST(FunctionCamera, delivers_what_the_function_makes_and_checks_the_format) {
  int n = 0;
  FunctionCamera ok("test", [&n](cv::Mat& out) {
    out = cv::Mat(2, 2, CV_8UC3, cv::Scalar(n, 0, 0));
    return ++n <= 2;
  });
  cv::Mat f;
  EXPECT_TRUE(ok.grab(f));
  EXPECT_TRUE(ok.grab(f));
  EXPECT_FALSE(ok.grab(f));
  FunctionCamera grey("grey", [](cv::Mat& out) {
    out = cv::Mat(2, 2, CV_8UC1, cv::Scalar(0));
    return true;
  });
  EXPECT_THROW(grey.grab(f), CameraError);
}

TEST(Dc1394Camera, without_a_firewire_camera_the_message_says_so) {
  // This machine has no FireWire camera: listing finds none or the bus is unreachable, and opening one says
  // clearly that there is no camera (and what to check), instead of crashing or hanging.
  bool bus = true;
  try {
    EXPECT_TRUE(list_dc1394_cameras().empty());
  } catch (const CameraError& e) {
    bus = false;
    EXPECT_NE(std::string(e.what()).find("no FireWire camera"), std::string::npos) << e.what();
  }
  try {
    Dc1394Camera cam("");
    FAIL() << "opened a camera that is not there: " << cam.describe();
  } catch (const CameraError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no FireWire camera"), std::string::npos) << msg;
    EXPECT_NE(msg.find("/dev/fw"), std::string::npos) << msg;  // what to check, permission included
    (void)bus;
  }
}

TEST(StopSignal, the_flag_is_raised_and_cleared_per_capture_run) {
  {
    const StopSignal stop;
    EXPECT_FALSE(stop.requested());
    StopSignal::raise_for_test();
    EXPECT_TRUE(stop.requested());
  }
  const StopSignal again;
  EXPECT_FALSE(again.requested());
}

}  // namespace
}  // namespace wmaze::io
