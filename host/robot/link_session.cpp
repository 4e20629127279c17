// robot::LinkSession: handshake as ARIA's asyncConnectHandler does it (docs/arcos.md §2.2), frames dispatched after it.
#include "robot/link_session.hpp"

#include <array>

#include "wmaze/protocol/args.hpp"
#include "wmaze/protocol/commands.hpp"
#include "wmaze/protocol/server_packets.hpp"

namespace wmaze::robot {

namespace {
constexpr std::uint8_t kSipStopped = 0x32;
constexpr std::uint8_t kSipMoving = 0x33;
}  // namespace

LinkSession::LinkSession(asio::io_context& io, std::string device_kind)
    : io_(io), work_(asio::make_work_guard(io)), kind_(std::move(device_kind)), port_(io), gap_timer_(io) {}

void LinkSession::open(const std::string& path, unsigned baud) {
  close();
  port_.open(path, baud);
  decoder_ = protocol::FrameDecoder{};
  lost_ = false;
  pending_.clear();
  port_.start_reading([this](std::span<const std::uint8_t> bytes) { on_bytes(bytes); },
                      [this](const std::error_code&) { lost_ = true; });
}

void LinkSession::close() {
  gap_timer_.cancel();
  port_.close();
}

void LinkSession::on_bytes(std::span<const std::uint8_t> bytes) {
  bytes_read_ += bytes.size();
  const auto now = std::chrono::steady_clock::now();
  const auto handle = [this](const protocol::DecoderEvent& e) { on_event(e); };
  // The timer may not have run yet (a busy host): bytes after a silence begin afresh all the same.
  if (inter_byte_timeout_.count() > 0 && !decoder_.idle() && now - last_bytes_at_ >= inter_byte_timeout_) {
    decoder_.time_out(handle);
  }
  last_bytes_at_ = now;
  decoder_.feed(bytes, handle);
  watch_gap();
}

void LinkSession::watch_gap() {
  if (inter_byte_timeout_.count() <= 0 || decoder_.idle()) return;
  gap_timer_.expires_at(last_bytes_at_ + inter_byte_timeout_);
  gap_timer_.async_wait([this](const std::error_code& ec) {
    if (ec || decoder_.idle()) return;
    // Bytes already waiting in the device (a descheduled host wakes to both) continue the frame: not a silence.
    if (port_.available() > 0 || std::chrono::steady_clock::now() - last_bytes_at_ < inter_byte_timeout_) return;
    decoder_.time_out([this](const protocol::DecoderEvent& e) { on_event(e); });
  });
}

void LinkSession::on_event(const protocol::DecoderEvent& e) {
  if (e.kind == protocol::DecoderEvent::Kind::kRejected) {
    stats_.rejected_bytes += e.bytes;
    if (e.cause == protocol::RejectCause::kBadChecksum) ++stats_.bad_checksums;
    return;
  }
  ++stats_.frames;
  if (handshaking_) {
    pending_.emplace_back(e.data.begin(), e.data.end());
  } else if (on_frame_) {
    on_frame_(e.frame());
  }
}

bool LinkSession::reconnect(const std::string& path, unsigned baud, std::chrono::steady_clock::duration window,
                            const std::function<void()>& open_session) {
  const auto deadline = std::chrono::steady_clock::now() + window;
  do {
    ++stats_.reconnects;
    try {
      open(path, baud);
      open_session();
      return true;
    } catch (const io::IoError&) {
      // The device (or its link) is not back yet: wait a little on the wall clock and retry.
      run_until([] { return false; }, std::chrono::milliseconds(200));
    } catch (const LinkError&) {
      run_until([] { return false; }, std::chrono::milliseconds(50));
    }
  } while (std::chrono::steady_clock::now() < deadline);
  return false;
}

bool LinkSession::send(std::span<const std::uint8_t> frame) {
  if (frame.empty()) return false;
  if (!port_.write(frame)) {
    lost_ = true;
    return false;
  }
  bytes_written_ += frame.size();
  return true;
}

bool LinkSession::flush_device() {
  ++stats_.flushes;
  const std::array<std::uint8_t, protocol::kMaxFrameBytes> zeros{};
  return send(zeros);
}

bool LinkSession::send_command(std::uint8_t number) {
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  return send(std::span(buf.data(), protocol::encode_command(number, buf)));
}

bool LinkSession::send_int(std::uint8_t number, std::int32_t value) {
  std::array<std::uint8_t, protocol::kMaxFrameBytes> buf{};
  return send(std::span(buf.data(), protocol::encode_int_command(number, value, buf)));
}

bool LinkSession::wait_frame(std::chrono::milliseconds timeout, std::vector<std::uint8_t>& frame) {
  if (!run_until([this] { return !pending_.empty() || lost_; }, timeout) || pending_.empty()) return false;
  frame = std::move(pending_.front());
  pending_.pop_front();
  return true;
}

DeviceIdentity LinkSession::handshake(const SessionOptions& options) {
  handshaking_ = true;
  struct Done {
    bool& flag;
    ~Done() { flag = false; }
  } done{handshaking_};
  if (options.radio_preamble) {
    constexpr std::array<std::uint8_t, 5> kWms2{'W', 'M', 'S', '2', '\r'};
    send(kWms2);
  }
  std::uint8_t expected = 0;
  int silent = 0;
  std::vector<std::uint8_t> frame;
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    ++stats_.handshake_attempts;
    if (lost_) throw LinkError(kind_ + " " + port_.path() + ": link lost during the handshake");
    send_command(expected);
    if (!wait_frame(options.sync_timeout, frame)) {
      if (++silent >= options.silent_tries)
        throw LinkError(kind_ + " " + port_.path() + ": no answer to SYNC" + std::to_string(expected) + " after " +
                        std::to_string(silent) + " tries");
      // ARIA: after two silent tries close any session a previous client left open, then start again.
      if (silent >= 2) send_int(protocol::command::kClose, 1);
      expected = 0;
      continue;
    }
    const protocol::FrameView view(frame);
    if (view.id() == kSipStopped || view.id() == kSipMoving || view.id() >= 0x60) {
      // A session is still open (SIPs or status packets): close it, drain, start over.
      send_int(protocol::command::kClose, 1);
      run_until([] { return false; }, options.sync_timeout / 5);
      pending_.clear();
      expected = 0;
      continue;
    }
    if (view.id() != expected) {
      expected = 0;
      continue;
    }
    if (expected < 2) {
      ++expected;
      continue;
    }
    protocol::Sync2Reply reply;
    protocol::decode_sync2_reply(view, reply);
    auto text = [](const protocol::WireString& s) { return std::string(s.view().data(), s.view().size()); };
    DeviceIdentity id{text(reply.name), text(reply.robot_class), text(reply.subclass)};
    // Frames after SYNC2 belong to the session proper.
    handshaking_ = false;
    while (!pending_.empty()) {
      std::vector<std::uint8_t> f = std::move(pending_.front());
      pending_.pop_front();
      if (on_frame_) on_frame_(protocol::FrameView(f));
    }
    return id;
  }
  throw LinkError(kind_ + " " + port_.path() + ": handshake did not complete in " +
                  std::to_string(options.max_attempts) + " attempts");
}

}  // namespace wmaze::robot
