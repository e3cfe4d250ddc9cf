// SPDX-License-Identifier: BSD-3-Clause
// What the live server costs the producer per frame: encode one 2048-point PointCloud2 and
// publish it, with 0..16 clients reading everything and with clients that never read.
// Listens on loopback: run it in a namespace of its own (unshare -rn, `ip link set lo up`).
#include <benchmark/benchmark.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <thread>

#include "omniprof/io/ros2_messages.hpp"
#include "omniprof/live/live_buffer_pool.hpp"
#include "omniprof/live/live_server.hpp"

namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

/// A client on a thread of its own that subscribes to channel 1 and reads (or not) until closed.
class BenchClient {
 public:
  BenchClient(std::uint16_t port, bool reads) : ws_(ioc_) {
    net::connect(ws_.next_layer(), tcp::resolver(ioc_).resolve("127.0.0.1", std::to_string(port)));
    ws_.set_option(websocket::stream_base::decorator([](websocket::request_type& r) {
      r.set(beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1");
    }));
    ws_.handshake("127.0.0.1", "/");
    ws_.write(net::buffer(std::string(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})")));
    if (reads) {
      thread_ = std::thread([this] {
        beast::flat_buffer b;
        beast::error_code ec;
        while (!ec) {
          ws_.read(b, ec);
          b.clear();
        }
      });
    }
  }
  ~BenchClient() {
    beast::error_code ignored;
    ws_.next_layer().shutdown(tcp::socket::shutdown_both, ignored);
    ws_.next_layer().close(ignored);
    if (thread_.joinable()) thread_.join();
  }

 private:
  net::io_context ioc_;
  websocket::stream<tcp::socket> ws_;
  std::thread thread_;
};

void publish_profiles(benchmark::State& state) {
  const auto readers = static_cast<int>(state.range(0));
  const auto stuck = static_cast<int>(state.range(1));
  omniprof::LiveServerOptions o;
  o.listen.port = 0;
  omniprof::LiveServer server(o);
  const auto channel = server.add_channel({"/p", "cdr", std::string(omniprof::kPointCloud2Type.name),
                                           std::string(omniprof::kPointCloud2Type.definition), "ros2msg"});
  std::vector<std::unique_ptr<BenchClient>> clients;
  for (int i = 0; i < readers + stuck; ++i) {
    clients.push_back(std::make_unique<BenchClient>(server.local_address().port, i < readers));
  }
  while (static_cast<int>(server.counters().clients) < readers + stuck ||
         (readers + stuck > 0 && !server.has_subscribers(channel))) {
    std::this_thread::yield();
  }
  std::vector<omniprof::CloudPoint> points(2048);
  omniprof::LiveBufferPool pool;
  std::int64_t t = 0;
  for (auto _ : state) {
    auto buffer = pool.acquire();
    omniprof::encode_point_cloud2(*buffer, {t, "sensor"}, points);
    server.publish(channel, t++, std::move(buffer));
  }
  const auto c = server.counters();
  state.counters["sent"] = static_cast<double>(c.sent);
  state.counters["replaced"] = static_cast<double>(c.replaced);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(publish_profiles)
    ->ArgNames({"readers", "stuck"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({8, 0})
    ->Args({16, 0})
    ->Args({8, 4})
    ->UseRealTime();

}  // namespace
