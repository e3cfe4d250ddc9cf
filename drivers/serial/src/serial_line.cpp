// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/serial/serial_line.hpp"

#include <sys/ioctl.h>
#include <termios.h>

#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <cerrno>
#include <cstring>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace asio = boost::asio;

struct SerialLine::Impl {
  asio::io_context io;
  asio::serial_port port{io};
  asio::steady_timer timer{io};
  std::string pending;      // bytes received but not yet returned as a line
  bool discarding = false;  // inside a line that was too long

  // Runs one asynchronous operation against the deadline: the timer cancels the
  // port's operation, the operation's completion cancels the timer.
  template <typename Start>
  void run(std::chrono::steady_clock::time_point deadline, Start start) {
    timer.expires_at(deadline);
    timer.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) port.cancel();
    });
    start([this] { timer.cancel(); });
    io.restart();
    io.run();
  }
};

namespace {

std::string describe_errno(const std::string& path, int err) {
  std::string text = path + ": " + std::strerror(err);
  if (err == EACCES) text += " (add the user to the 'dialout' group, or see docs/lasers.md for a udev rule)";
  if (err == EBUSY) text += " (another program holds the port)";
  return text;
}

}  // namespace

SerialLine::SerialLine(SerialLineConfig config)
    : config_(std::move(config)), impl_(std::make_unique<Impl>()) {
  if (config_.data_bits < 5 || config_.data_bits > 8) throw ConfigError("data_bits", "must be 5 to 8");
  if (config_.stop_bits != 1 && config_.stop_bits != 2) throw ConfigError("stop_bits", "must be 1 or 2");
  if (config_.baud == 0) throw ConfigError("baud", "must be positive");
  boost::system::error_code ec;
  impl_->port.open(config_.path, ec);
  if (ec) throw DeviceError("serial port " + describe_errno(config_.path, ec.value()));
  if (!::isatty(impl_->port.native_handle()))
    throw DeviceError("serial port " + config_.path + ": not a terminal device");
  // Exclusive mode: a second program opening the port gets EBUSY instead of
  // silently stealing replies.
  ::ioctl(impl_->port.native_handle(), TIOCEXCL);
  using P = asio::serial_port_base;
  const auto parity = config_.parity == Parity::None  ? P::parity::none
                      : config_.parity == Parity::Odd ? P::parity::odd
                                                      : P::parity::even;
  const auto flow = config_.flow == FlowControl::None       ? P::flow_control::none
                    : config_.flow == FlowControl::Software ? P::flow_control::software
                                                            : P::flow_control::hardware;
  impl_->port.set_option(P::baud_rate(config_.baud), ec);
  if (!ec) impl_->port.set_option(P::character_size(config_.data_bits), ec);
  if (!ec) impl_->port.set_option(P::parity(parity), ec);
  if (!ec)
    impl_->port.set_option(P::stop_bits(config_.stop_bits == 1 ? P::stop_bits::one : P::stop_bits::two), ec);
  if (!ec) impl_->port.set_option(P::flow_control(flow), ec);
  if (ec) throw DeviceError("serial port " + config_.path + ": cannot set line parameters: " + ec.message());
}

SerialLine::~SerialLine() = default;

void SerialLine::write(std::string_view bytes, std::chrono::milliseconds timeout) {
  boost::system::error_code result;
  std::size_t written = 0;
  impl_->run(std::chrono::steady_clock::now() + timeout, [&](auto done) {
    asio::async_write(impl_->port, asio::buffer(bytes.data(), bytes.size()),
                      [&, done](const boost::system::error_code& ec, std::size_t n) {
                        result = ec;
                        written = n;
                        done();
                      });
  });
  if (written == bytes.size()) return;
  if (result == asio::error::operation_aborted) {
    throw DeviceError("serial port " + config_.path + ": write timed out after " +
                      std::to_string(timeout.count()) + " ms");
  }
  throw DeviceLostError("serial port " + config_.path + ": write failed: " + result.message());
}

LineResult SerialLine::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto& pending = impl_->pending;
  for (;;) {
    // Take a complete line from what has arrived.
    std::size_t start = 0;
    while (start < pending.size()) {
      const auto end = pending.find_first_of("\r\n", start);
      if (end == std::string::npos) break;
      const bool was_discarding = impl_->discarding;
      impl_->discarding = false;
      if (end > start && !was_discarding) {
        LineResult line{LineStatus::Oversized, {}};
        if (end - start <= config_.max_line) line = {LineStatus::Line, pending.substr(start, end - start)};
        pending.erase(0, end + 1);
        return line;
      }
      start = end + 1;
    }
    pending.erase(0, start);
    if (pending.size() > config_.max_line) {
      pending.clear();
      if (!impl_->discarding) {
        impl_->discarding = true;
        return {LineStatus::Oversized, {}};
      }
    }
    if (std::chrono::steady_clock::now() >= deadline) return {};

    std::array<char, 512> chunk{};
    boost::system::error_code result;
    std::size_t received = 0;
    impl_->run(deadline, [&](auto done) {
      impl_->port.async_read_some(asio::buffer(chunk),
                                  [&, done](const boost::system::error_code& ec, std::size_t n) {
                                    result = ec;
                                    received = n;
                                    done();
                                  });
    });
    pending.append(chunk.data(), received);
    if (result && result != asio::error::operation_aborted) {
      throw DeviceLostError("serial port " + config_.path + ": " + result.message());
    }
  }
}

void SerialLine::discard_input() {
  ::tcflush(impl_->port.native_handle(), TCIFLUSH);
  impl_->pending.clear();
  impl_->discarding = false;
}

}  // namespace omniprof
