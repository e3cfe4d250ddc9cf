// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/udp_pose_listener.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <thread>
#include <vector>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace asio = boost::asio;
using asio::ip::udp;

struct UdpPoseListener::Impl {
  UdpPoseListener& owner;
  asio::io_context io;
  udp::socket socket{io};
  udp::endpoint sender;
  std::vector<char> datagram;  // one receive buffer, sized once
  PoseStreamDecoder decoder;
  PoseStreamDecoder::Sink sink;
  std::thread thread;

  explicit Impl(UdpPoseListener& o) : owner(o), decoder(o.config().format, o.config().max_line) {
    // One byte more than allowed, so an oversized datagram is recognised rather than truncated silently.
    datagram.resize(o.config().max_datagram + 1);
    sink = [this](const PoseSample& s) { owner.ingest(s, monotonic_now_ns()); };
  }

  void receive() {
    socket.async_receive_from(asio::buffer(datagram), sender,
                              [this](const boost::system::error_code& ec, std::size_t n) {
                                if (ec == asio::error::operation_aborted) return;
                                if (!ec) {
                                  if (n > owner.config().max_datagram) {
                                    decoder.drop_oversized();
                                  } else {
                                    decoder.feed_datagram(std::span<const char>(datagram.data(), n), sink);
                                  }
                                  owner.set_decoder_counters(decoder.counters());
                                }
                                receive();
                              });
  }
};

UdpPoseListener::UdpPoseListener(std::string bind_address, std::uint16_t port, OdometryConfig config)
    : OdometrySource(config), address_(bind_address.empty() ? "127.0.0.1" : std::move(bind_address)) {
  impl_ = std::make_unique<Impl>(*this);
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(address_, ec);
  if (ec) throw ConfigError("odometry", "'" + address_ + "' is not an IP address");
  const udp::endpoint endpoint(address, port);
  impl_->socket.open(endpoint.protocol(), ec);
  if (!ec) impl_->socket.bind(endpoint, ec);
  if (ec)
    throw DeviceError("odometry: cannot listen on udp://" + address_ + ":" + std::to_string(port) + ": " +
                      ec.message());
  port_ = impl_->socket.local_endpoint().port();
  set_connected(true);
  impl_->receive();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

UdpPoseListener::~UdpPoseListener() {
  impl_->io.stop();
  impl_->thread.join();
}

std::string UdpPoseListener::describe() const {
  return "udp://" + address_ + ":" + std::to_string(local_port());
}

}  // namespace omniprof
