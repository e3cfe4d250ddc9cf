// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/live/live_server.hpp"

#include <fmt/format.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <thread>

#include "live_hub.hpp"
#include "omniprof/core/errors.hpp"
#include "static_files.hpp"
#include "ws_client.hpp"

namespace omniprof {
namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

namespace {

constexpr auto kHttpTimeout = std::chrono::seconds(30);

bool offers_subprotocol(const http::request<http::string_body>& req) {
  const auto field = req[http::field::sec_websocket_protocol];
  const std::string_view offered(field.data(), field.size());
  return offered.find(live::kSubprotocol) != std::string_view::npos;
}

http::response<http::string_body> text_response(const http::request<http::string_body>& req,
                                                http::status status, std::string body,
                                                std::string type = "text/plain; charset=utf-8") {
  http::response<http::string_body> res{status, req.version()};
  res.set(http::field::server, "omniprof");
  res.set(http::field::content_type, type);
  res.set(http::field::cache_control, "no-cache");
  res.keep_alive(req.keep_alive());
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

/// One HTTP connection: static files, until it asks for the WebSocket upgrade.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, live::Hub& hub, const std::filesystem::path& assets)
      : stream_(std::move(socket)), hub_(hub), assets_(assets) {}

  void read() {
    request_ = {};
    stream_.expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, request_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec) return;  // closed, timed out or not HTTP: the connection just goes
    if (websocket::is_upgrade(request_)) return upgrade();
    if (request_.method() != http::verb::get && request_.method() != http::verb::head) {
      return reply(text_response(request_, http::status::method_not_allowed, "GET only\n"));
    }
    const auto target = request_.target();
    auto file = live::load_static_file(assets_, std::string_view(target.data(), target.size()));
    if (!file) return reply(text_response(request_, http::status::not_found, "not found\n"));
    reply(text_response(request_, http::status::ok, std::move(file->body), std::move(file->content_type)));
  }

  void upgrade() {
    if (!offers_subprotocol(request_)) {
      return reply(text_response(
          request_, http::status::bad_request,
          fmt::format("WebSocket clients must offer the subprotocol {}\n", live::kSubprotocol)));
    }
    if (hub_.full())
      return reply(text_response(request_, http::status::service_unavailable, "too many clients\n"));
    std::make_shared<live::WsClient>(std::move(stream_), hub_)->run(std::move(request_));
  }

  void reply(http::response<http::string_body> res) {
    response_ = std::move(res);
    http::async_write(stream_, response_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec || !self->response_.keep_alive()) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }

  beast::tcp_stream stream_;
  live::Hub& hub_;
  const std::filesystem::path& assets_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  http::response<http::string_body> response_;
};

}  // namespace

class LiveServer::Impl {
 public:
  explicit Impl(LiveServerOptions options)
      : options_(std::move(options)), hub_(options_.name, options_.max_clients), acceptor_(ioc_) {
    bind();
    accept();
    thread_ = std::thread([this] { ioc_.run(); });
  }

  ~Impl() {
    // Pending operations are destroyed with the io_context; their connections close then.
    ioc_.stop();
    thread_.join();
  }

  live::Hub& hub() { return hub_; }
  ListenAddress local() const { return local_; }

 private:
  void bind() {
    const std::string where = fmt::format("{}:{}", options_.listen.address, options_.listen.port);
    beast::error_code ec;
    const auto address = net::ip::make_address(options_.listen.address, ec);
    if (ec) throw ConfigError("listen", "'" + options_.listen.address + "' is not a numeric IP address");
    const tcp::endpoint endpoint(address, options_.listen.port);
    const auto fail = [&](const char* what) {
      throw IoError(fmt::format("cannot listen on {}: {} ({})", where, ec.message(), what));
    };
    if (acceptor_.open(endpoint.protocol(), ec)) fail("socket");
    if (acceptor_.set_option(net::socket_base::reuse_address(true), ec)) fail("SO_REUSEADDR");
    if (acceptor_.bind(endpoint, ec))
      fail(ec == net::error::address_in_use ? "the port is in use" : "bind refused");
    if (acceptor_.listen(net::socket_base::max_listen_connections, ec)) fail("listen");
    local_ = {acceptor_.local_endpoint().address().to_string(), acceptor_.local_endpoint().port()};
  }

  void accept() {
    acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (!ec) std::make_shared<HttpSession>(std::move(socket), hub_, options_.assets)->read();
      // Errors such as EMFILE are transient; the listener keeps going.
      if (acceptor_.is_open()) accept();
    });
  }

  LiveServerOptions options_;
  live::Hub hub_;  // before the io_context: it outlives the clients that pending handlers own
  net::io_context ioc_{1};
  tcp::acceptor acceptor_;
  ListenAddress local_;
  std::thread thread_;
};

LiveServer::LiveServer(LiveServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}
LiveServer::~LiveServer() = default;

ListenAddress LiveServer::local_address() const { return impl_->local(); }
LiveServer::ChannelId LiveServer::add_channel(const LiveChannel& channel) {
  return impl_->hub().add_channel(channel);
}
bool LiveServer::has_subscribers(ChannelId channel) const { return impl_->hub().has_subscribers(channel); }
void LiveServer::publish(ChannelId channel, std::int64_t time_ns,
                         std::shared_ptr<const std::vector<std::uint8_t>> payload) {
  impl_->hub().publish(channel, time_ns, std::move(payload));
}
LiveServerCounters LiveServer::counters() const { return impl_->hub().counters(); }

}  // namespace omniprof
