// `wmaze devices`: the USB-serial adapters (VID:PID, serial, tty) and FireWire cameras on this machine.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/output.hpp"
#include "io/serial_port.hpp"
#include "io/usb_devices.hpp"
#include "sil_commands.hpp"

namespace wmaze::app {

namespace {

int devices(bool json) {
  std::vector<io::UsbSerialAdapter> adapters;
  std::string usb_note;
  try {
    adapters = io::list_usb_serial();
  } catch (const io::IoError& e) {
    usb_note = e.what();
  }
  std::string cam_note;
  const std::vector<io::FirewireCamera> cameras = io::list_firewire_cameras(&cam_note);
  char id[16];
  if (json) {
    nlohmann::json j = {{"usb_serial", nlohmann::json::array()}, {"firewire_cameras", nlohmann::json::array()}};
    for (const auto& a : adapters) {
      std::snprintf(id, sizeof id, "%04x:%04x", a.vid, a.pid);
      j["usb_serial"].push_back({{"id", id}, {"serial", a.serial}, {"manufacturer", a.manufacturer},
                                 {"product", a.product}, {"usb_path", a.sysfs_name}, {"ttys", a.ttys}});
    }
    for (const auto& c : cameras) j["firewire_cameras"].push_back({{"guid", c.guid}, {"unit", c.unit}, {"vendor", c.vendor}, {"model", c.model}});
    if (!usb_note.empty()) j["usb_note"] = usb_note;
    if (!cam_note.empty()) j["firewire_note"] = cam_note;
    cli::print_json(j);
    return 0;
  }
  std::printf("USB-serial adapters (name a device VID:PID or VID:PID/SERIAL in --pioneer/--ir):\n");
  if (adapters.empty()) std::printf("  none%s\n", usb_note.empty() ? "" : (" (" + usb_note + ")").c_str());
  for (const auto& a : adapters) {
    std::snprintf(id, sizeof id, "%04x:%04x", a.vid, a.pid);
    std::string ttys;
    for (const auto& t : a.ttys) ttys += t + ' ';
    std::printf("  %s%s  %s %s %s  (usb %s)\n", id, a.serial.empty() ? "" : ("/" + a.serial).c_str(), ttys.c_str(),
                a.manufacturer.c_str(), a.product.c_str(), a.sysfs_name.c_str());
  }
  std::printf("FireWire cameras (libdc1394):\n");
  if (cameras.empty()) std::printf("  none%s\n", cam_note.empty() ? "" : (" (" + cam_note + ")").c_str());
  for (const auto& c : cameras) {
    std::printf("  guid %016llx unit %d  %s %s\n", static_cast<unsigned long long>(c.guid), c.unit, c.vendor.c_str(),
                c.model.c_str());
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

void add_devices_command(CLI::App& app, std::function<int()>& run_fn) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("devices", "List USB-serial adapters (VID:PID, serial, tty) and FireWire cameras");
  cmd->add_flag("--json", *json, "Print as JSON");
  cmd->callback([json, &run_fn] { run_fn = [json] { return devices(*json); }; });
}

}  // namespace wmaze::app
