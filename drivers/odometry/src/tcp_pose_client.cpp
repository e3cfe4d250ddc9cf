// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/tcp_pose_client.hpp"

#include <array>
#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <thread>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace asio = boost::asio;
using asio::ip::tcp;

struct TcpPoseClient::Impl {
  TcpPoseClient& owner;
  asio::io_context io;
  tcp::resolver resolver{io};
  tcp::socket socket{io};
  asio::steady_timer timer{io};
  std::array<char, 4096> chunk{};
  PoseStreamDecoder decoder;
  PoseStreamDecoder::Sink sink;
  std::chrono::milliseconds backoff;
  std::thread thread;

  explicit Impl(TcpPoseClient& o)
      : owner(o), decoder(o.config().format, o.config().max_line), backoff(o.config().backoff_min) {
    sink = [this](const PoseSample& s) { owner.ingest(s, monotonic_now_ns()); };
  }

  void connect() {
    resolver.async_resolve(
        owner.host_, std::to_string(owner.port_),
        [this](const boost::system::error_code& ec, const tcp::resolver::results_type& results) {
          if (ec) return retry("cannot resolve " + owner.host_ + ": " + ec.message());
          asio::async_connect(socket, results,
                              [this](const boost::system::error_code& ec2, const tcp::endpoint&) {
                                if (ec2) return retry("cannot connect: " + ec2.message());
                                backoff = owner.config().backoff_min;
                                decoder.reset();  // a new stream starts at a line boundary
                                owner.set_connected(true);
                                read();
                              });
        });
  }

  void read() {
    socket.async_read_some(asio::buffer(chunk), [this](const boost::system::error_code& ec, std::size_t n) {
      if (n > 0) {
        decoder.feed(std::span<const char>(chunk.data(), n), sink);
        owner.set_decoder_counters(decoder.counters());
      }
      if (ec) {
        owner.set_connected(false, ec == asio::error::eof ? "peer closed the connection" : ec.message());
        return retry({});
      }
      read();
    });
  }

  void retry(const std::string& error) {
    boost::system::error_code ignored;
    socket.close(ignored);
    if (!error.empty()) owner.set_connected(false, error);
    timer.expires_after(backoff);
    backoff = std::min(backoff * 2, owner.config().backoff_max);
    timer.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) connect();
    });
  }
};

TcpPoseClient::TcpPoseClient(std::string host, std::uint16_t port, OdometryConfig config)
    : OdometrySource(config), host_(std::move(host)), port_(port) {
  if (host_.empty()) throw ConfigError("odometry", "tcp:// needs a host");
  if (port_ == 0) throw ConfigError("odometry", "tcp:// needs a port");
  if (config.backoff_min.count() <= 0 || config.backoff_max < config.backoff_min) {
    throw ConfigError("odometry.backoff", "needs 0 < backoff_min <= backoff_max");
  }
  impl_ = std::make_unique<Impl>(*this);
  impl_->connect();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

TcpPoseClient::~TcpPoseClient() {
  impl_->io.stop();
  impl_->thread.join();
}

std::string TcpPoseClient::describe() const { return "tcp://" + host_ + ":" + std::to_string(port_); }

}  // namespace omniprof
