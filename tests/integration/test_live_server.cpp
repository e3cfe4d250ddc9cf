// SPDX-License-Identifier: BSD-3-Clause
// The live server on real sockets (run in a network namespace of its own): the Foxglove
// WebSocket handshake and data, the page over HTTP, and clients that misbehave.
#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "omniprof/core/errors.hpp"
#include "omniprof/live/live_buffer_pool.hpp"
#include "omniprof/live/live_server.hpp"

namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using omniprof::LiveServer;

std::shared_ptr<const std::vector<std::uint8_t>> bytes(std::size_t n, std::uint8_t fill) {
  return std::make_shared<const std::vector<std::uint8_t>>(n, fill);
}

/// A synchronous Foxglove client.
class Client {
 public:
  explicit Client(std::uint16_t port, bool subprotocol = true) : ws_(ioc_) {
    net::connect(ws_.next_layer(), tcp::resolver(ioc_).resolve("127.0.0.1", std::to_string(port)));
    if (subprotocol) {
      ws_.set_option(websocket::stream_base::decorator([](websocket::request_type& r) {
        r.set(http::field::sec_websocket_protocol, "foxglove.websocket.v1");
      }));
    }
    websocket::response_type res;
    ws_.handshake(res, "127.0.0.1", "/");
    protocol_ = std::string(res[http::field::sec_websocket_protocol]);
  }
  nlohmann::json read_json() {
    const std::string text = read();
    EXPECT_TRUE(ws_.got_text());
    return nlohmann::json::parse(text);
  }
  std::string read() {
    beast::flat_buffer b;
    ws_.read(b);
    return beast::buffers_to_string(b.data());
  }
  /// Reads until a MessageData arrives; returns {subscription, time, payload size}.
  std::tuple<std::uint32_t, std::int64_t, std::size_t, std::uint8_t> read_message() {
    for (;;) {
      const std::string m = read();
      if (ws_.got_text()) continue;  // status and the like
      std::uint32_t sub = 0;
      std::int64_t time = 0;
      EXPECT_EQ(static_cast<std::uint8_t>(m.at(0)), 0x01);
      std::memcpy(&sub, m.data() + 1, 4);
      std::memcpy(&time, m.data() + 5, 8);
      return {sub, time, m.size() - 13, m.size() > 13 ? static_cast<std::uint8_t>(m[13]) : 0};
    }
  }
  void send(const nlohmann::json& j) {
    ws_.text(true);
    ws_.write(net::buffer(j.dump()));
  }
  void send_binary(const std::string& data) {
    ws_.binary(true);
    ws_.write(net::buffer(data));
  }
  /// Subscribes and waits until the server has it: requests are handled in order, so the
  /// reply to a bogus unsubscribe sent after it comes once the subscription is in place.
  void subscribe(std::uint32_t id, std::uint32_t channel) {
    send({{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}});
    send({{"op", "unsubscribe"}, {"subscriptionIds", {0xffffffffU}}});
    while (read_json()["op"] != "status") {
    }
  }
  /// serverInfo and advertise; returns the channel list.
  nlohmann::json handshake() {
    EXPECT_EQ(read_json()["op"], "serverInfo");
    nlohmann::json adv = read_json();
    EXPECT_EQ(adv["op"], "advertise");
    return adv["channels"];
  }
  const std::string& protocol() const { return protocol_; }

 private:
  net::io_context ioc_;
  websocket::stream<tcp::socket> ws_;
  std::string protocol_;
};

omniprof::LiveChannel cdr_channel(const std::string& topic) {
  return {topic, "cdr", "sensor_msgs/msg/PointCloud2", "uint32 height\n", "ros2msg"};
}

class LiveServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    assets_ = std::filesystem::temp_directory_path() / ("live_assets_" + std::to_string(::getpid()));
    std::filesystem::create_directories(assets_);
    std::ofstream(assets_ / "index.html") << "<!doctype html><title>t</title>";
    std::ofstream(assets_ / "app.js") << "export {};";
    omniprof::LiveServerOptions o;
    o.listen.port = 0;
    o.assets = assets_;
    server_ = std::make_unique<LiveServer>(o);
    a_ = server_->add_channel(cdr_channel("/a"));
    b_ = server_->add_channel(cdr_channel("/b"));
    port_ = server_->local_address().port;
  }
  void TearDown() override {
    server_.reset();
    std::filesystem::remove_all(assets_);
  }

  std::filesystem::path assets_;
  std::unique_ptr<LiveServer> server_;
  LiveServer::ChannelId a_ = 0, b_ = 0;
  std::uint16_t port_ = 0;
};

TEST_F(LiveServerTest, HandshakeNegotiatesTheSubprotocolAndAdvertisesEveryChannel) {
  Client c(port_);
  EXPECT_EQ(c.protocol(), "foxglove.websocket.v1");
  const nlohmann::json channels = c.handshake();
  ASSERT_EQ(channels.size(), 2U);
  EXPECT_EQ(channels[0]["id"], a_);
  EXPECT_EQ(channels[0]["topic"], "/a");
  EXPECT_EQ(channels[0]["encoding"], "cdr");
  EXPECT_EQ(channels[0]["schemaEncoding"], "ros2msg");
  EXPECT_EQ(channels[1]["topic"], "/b");
  // A channel added while serving is advertised to connected clients.
  server_->add_channel({"/status", "json", "omniprof.Status", "{}", "jsonschema"});
  const nlohmann::json more = c.read_json();
  EXPECT_EQ(more["op"], "advertise");
  EXPECT_EQ(more["channels"][0]["id"], 3);
}

TEST_F(LiveServerTest, SubscribedChannelsArriveAsMessageData) {
  Client c(port_);
  c.handshake();
  EXPECT_FALSE(server_->has_subscribers(a_));
  c.subscribe(7, a_);
  server_->publish(b_, 1, bytes(10, 0xbb));  // not subscribed: never sent
  server_->publish(a_, 123456789012345, bytes(100, 0xaa));
  const auto [sub, time, size, first] = c.read_message();
  EXPECT_EQ(sub, 7U);
  EXPECT_EQ(time, 123456789012345);
  EXPECT_EQ(size, 100U);
  EXPECT_EQ(first, 0xaa);
  c.send({{"op", "unsubscribe"}, {"subscriptionIds", {7}}});
  while (server_->has_subscribers(a_)) std::this_thread::yield();
}

TEST_F(LiveServerTest, UnknownChannelOrSubscriptionIsAStatusAndTheClientStays) {
  Client c(port_);
  c.handshake();
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", 99}}}}});
  nlohmann::json status = c.read_json();
  EXPECT_EQ(status["op"], "status");
  EXPECT_EQ(status["level"], 1);
  EXPECT_NE(status["message"].get<std::string>().find("unknown channel 99"), std::string::npos);
  c.send({{"op", "unsubscribe"}, {"subscriptionIds", {5}}});
  EXPECT_NE(c.read_json()["message"].get<std::string>().find("unknown subscription 5"), std::string::npos);
  c.subscribe(1, a_);
  server_->publish(a_, 5, bytes(3, 1));
  EXPECT_EQ(std::get<1>(c.read_message()), 5);
  EXPECT_EQ(server_->counters().protocol_errors, 3U);  // and the bogus unsubscribe of subscribe()
}

TEST_F(LiveServerTest, GarbageGetsAnErrorStatusOrClosesThatConnectionOnly) {
  Client c(port_);
  c.handshake();
  c.send_binary(std::string("\x02garbage", 8));
  EXPECT_EQ(c.read_json()["level"], 2);
  c.send(nlohmann::json("not an object"));
  EXPECT_EQ(c.read_json()["level"], 2);
  c.send({{"op", "subscribe"}, {"subscriptions", "x"}});
  EXPECT_EQ(c.read_json()["level"], 2);
  {
    // Bytes that are neither HTTP nor WebSocket: the connection goes, nothing else.
    net::io_context ioc;
    tcp::socket raw(ioc);
    raw.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port_));
    const std::string junk(4096, '\x07');
    net::write(raw, net::buffer(junk));
    std::array<char, 256> sink{};
    beast::error_code ec;
    while (!ec) raw.read_some(net::buffer(sink), ec);  // until the server closes it
  }
  Client after(port_);
  EXPECT_EQ(after.handshake().size(), 2U);
  c.subscribe(2, b_);
  server_->publish(b_, 9, bytes(1, 2));
  EXPECT_EQ(std::get<1>(c.read_message()), 9);
}

TEST_F(LiveServerTest, AClientThatNeverReadsNeitherStallsThePublisherNorTheOthers) {
  Client stuck(port_);
  stuck.handshake();
  stuck.subscribe(1, a_);
  Client good(port_);
  good.handshake();
  good.subscribe(4, a_);
  while (server_->counters().clients < 2) std::this_thread::yield();
  // 2000 messages of 256 kB (500 MB) far exceed what the stuck client's socket buffers hold.
  omniprof::LiveBufferPool pool;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    auto b = pool.acquire();
    b->assign(256 * 1024, static_cast<std::uint8_t>(i));
    server_->publish(a_, i, std::move(b));
  }
  EXPECT_EQ(server_->counters().published, static_cast<std::uint64_t>(n));
  EXPECT_GT(server_->counters().replaced, 0U);
  // Latest wins: the good client gets the last message sooner or later.
  std::int64_t last = -1;
  while (last != n - 1) last = std::get<1>(good.read_message());
}

TEST_F(LiveServerTest, TwentyClientsAllGetTheLatestMessage) {
  std::vector<std::unique_ptr<Client>> clients;
  for (int i = 0; i < 20; ++i) {
    clients.push_back(std::make_unique<Client>(port_));
    clients.back()->handshake();
    clients.back()->subscribe(static_cast<std::uint32_t>(i), a_);
  }
  const int n = 500;
  for (int i = 0; i < n; ++i) server_->publish(a_, i, bytes(4096, 1));
  for (int i = 0; i < 20; ++i) {
    // Latest wins: a client may miss earlier messages, never the last one.
    std::int64_t last = -1;
    while (last != n - 1) {
      const auto [sub, time, size, first] = clients[i]->read_message();
      EXPECT_EQ(sub, static_cast<std::uint32_t>(i));
      last = time;
    }
  }
  EXPECT_EQ(server_->counters().clients, 20U);
}

std::pair<int, std::string> http_get(std::uint16_t port, const std::string& target) {
  net::io_context ioc;
  beast::tcp_stream s(ioc);
  s.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> req{http::verb::get, target, 11};
  req.set(http::field::host, "127.0.0.1");
  http::write(s, req);
  beast::flat_buffer b;
  http::response<http::string_body> res;
  http::read(s, b, res);
  return {res.result_int(), std::string(res[http::field::content_type])};
}

TEST_F(LiveServerTest, HttpServesThePageAndNothingOutsideIt) {
  EXPECT_EQ(http_get(port_, "/"), std::make_pair(200, std::string("text/html; charset=utf-8")));
  EXPECT_EQ(http_get(port_, "/app.js?v=1").first, 200);
  EXPECT_EQ(http_get(port_, "/../../etc/passwd").first, 404);
  EXPECT_EQ(http_get(port_, "/%2e%2e/etc/passwd").first, 404);
  EXPECT_EQ(http_get(port_, "/missing.js").first, 404);
}

TEST_F(LiveServerTest, AWebSocketWithoutTheSubprotocolIsRefused) {
  EXPECT_THROW(Client(port_, false), beast::system_error);
  Client ok(port_);
  EXPECT_EQ(ok.handshake().size(), 2U);
}

TEST_F(LiveServerTest, APortInUseIsAClearError) {
  omniprof::LiveServerOptions o;
  o.listen.port = port_;
  try {
    LiveServer second(o);
    FAIL() << "bound a port in use";
  } catch (const omniprof::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("the port is in use"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(port_)), std::string::npos) << e.what();
  }
}

}  // namespace
