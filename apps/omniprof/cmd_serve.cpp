// SPDX-License-Identifier: BSD-3-Clause
// `omniprof serve DATASET|URI`: a dataset (or any source) replayed as if live on the live
// view's server: the page at http://ADDR:PORT/ and Foxglove WebSocket on the same port.
// docs/live.md.
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <optional>
#include <span>
#include <thread>

#include "commands.hpp"
#include "listen_option.hpp"
#include "number_option.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/extractor.hpp"
#include "omniprof/core/frame_source.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/laser/shutdown_signals.hpp"
#include "omniprof/live/live_assets.hpp"
#include "omniprof/live/live_publisher.hpp"

namespace omniprof::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct ServeArgs {
  std::string input;
  std::string listen = "127.0.0.1:8765";
  double rate = 0;
  bool loop = false;
  bool quiet = false;
  bool json = false;
};

std::string uri_of(const std::string& input) {
  return std::filesystem::is_directory(input) ? "replay:" + input : input;
}

/// Paces frames at `rate` Hz, or at their recorded timestamps when `rate` is 0.
class Pacer {
 public:
  explicit Pacer(double rate) : rate_(rate) {}
  void wait(const FrameInfo& info) {
    if (!start_) {
      start_ = Clock::now();
      first_ns_ = info.device_timestamp_ns;
    }
    const auto offset =
        rate_ > 0
            ? std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(count_) * 1e9 / rate_))
            : std::chrono::nanoseconds(std::max<std::int64_t>(0, info.device_timestamp_ns - first_ns_));
    ++count_;
    std::this_thread::sleep_until(*start_ + offset);
  }
  void restart() { start_.reset(), count_ = 0; }

 private:
  double rate_;
  std::optional<Clock::time_point> start_;
  std::int64_t first_ns_ = 0;
  std::uint64_t count_ = 0;
};

struct ServeTotals {
  std::uint64_t frames = 0;
  std::uint64_t loops = 0;
};

class Replay {
 public:
  Replay(const ServeArgs& a, LiveServer& server, const std::atomic<bool>& stop)
      : args_(a),
        uri_(uri_of(a.input)),
        source_(open_source(uri_)),
        extractor_(source_->sensor()),
        odometry_(source_->odometry()),  // a dataset's odometry.csv, the simulation's trajectory
        publisher_(server, source_->sensor()),
        pacer_(a.rate),
        stop_(stop) {}

  ServeTotals run() {
    source_->start();
    auto next_status = Clock::now();
    while (!stop_.load()) {
      if (Clock::now() >= next_status) {
        publish_status();
        next_status += std::chrono::milliseconds(500);
      }
      if (ended_) {
        publisher_.refresh();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));  // keep serving what was shown last
        continue;
      }
      FetchResult r = source_->next(std::chrono::milliseconds(100));
      if (r.status == FetchStatus::EndOfStream) {
        end_of_stream();
      } else if (r.status == FetchStatus::Frame) {
        serve(r.frame);
      }
    }
    source_->stop();
    return totals_;
  }

  const LivePublisher& publisher() const { return publisher_; }

 private:
  void serve(const Frame& f) {
    pacer_.wait(f.info());
    extractor_.extract(f.view(), f.info(), profile_);
    std::optional<Eigen::Isometry3d> pose = Eigen::Isometry3d::Identity();
    if (!odometry_.empty()) pose = pose_at(odometry_, f.info().device_timestamp_ns);
    publisher_.publish_frame(f.view(), profile_, pose);
    ++totals_.frames;
    ++frames_since_status_;
    incomplete_ += f.info().status == FrameStatus::Incomplete;
  }

  void end_of_stream() {
    if (!args_.loop) {
      ended_ = true;
      if (!args_.quiet) fmt::print(stderr, "omniprof: end of {}; serving until interrupted\n", uri_);
      return;
    }
    ++totals_.loops;
    source_->stop();
    source_ = open_source(uri_);
    odometry_ = source_->odometry();  // the old span died with the old source
    source_->start();
    publisher_.reset_cloud();
    pacer_.restart();
  }

  void publish_status() {
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last_status_).count();
    LiveStatus s;
    s.source = source_->describe();
    s.fps =
        dt > 0 && last_status_ != Clock::time_point{} ? static_cast<double>(frames_since_status_) / dt : 0.0;
    s.frames = totals_.frames;
    s.dropped = source_->counters().dropped;
    s.incomplete = incomplete_;
    s.odometry_lost = !odometry_.empty() && !last_pose_ok();
    publisher_.publish_status(s);
    last_status_ = now;
    frames_since_status_ = 0;
  }

  bool last_pose_ok() const { return pose_at(odometry_, profile_.frame.device_timestamp_ns).has_value(); }

  const ServeArgs& args_;
  std::string uri_;
  std::unique_ptr<FrameSource> source_;
  Extractor extractor_;
  std::span<const PoseSample> odometry_;  // the source's own
  LivePublisher publisher_;
  Pacer pacer_;
  const std::atomic<bool>& stop_;
  Profile profile_;
  ServeTotals totals_;
  std::uint64_t incomplete_ = 0;
  std::uint64_t frames_since_status_ = 0;
  Clock::time_point last_status_{};
  bool ended_ = false;
};

int run(const ServeArgs& a) {
  std::atomic<bool> stop{false};
  ShutdownSignals signals([&](int) { stop.store(true); });
  LiveServerOptions so;
  so.listen = parse_listen_address(a.listen);
  so.assets = default_live_assets();
  LiveServer server(so);
  Replay replay(a, server, stop);
  const ListenAddress at = server.local_address();
  if (!a.quiet) {
    fmt::print(stderr, "omniprof: serving http://{0}:{1}/ (Foxglove WebSocket: ws://{0}:{1})\n", at.address,
               at.port);
  }
  const ServeTotals t = replay.run();
  if (a.json) {
    const LiveServerCounters c = server.counters();
    const LivePublisherCounters p = replay.publisher().counters();
    print_json({{"frames", t.frames},
                {"loops", t.loops},
                {"profiles", p.profiles},
                {"clouds", p.clouds},
                {"images", p.images},
                {"cloud_points", p.cloud_points},
                {"clients", c.accepted},
                {"sent", c.sent},
                {"replaced", c.replaced},
                {"protocol_errors", c.protocol_errors},
                {"port", at.port}});
  }
  return 0;
}

}  // namespace

void register_serve(CLI::App& app, Action& action) {
  auto a = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand("serve",
                                 "Replay a dataset (or any source) as if live: the page and Foxglove "
                                 "WebSocket on one port (docs/live.md)");
  cmd->add_option("INPUT", a->input, "Dataset folder, or a source URI (replay:, sim:, aravis:)")->required();
  cmd->add_option("--listen", a->listen,
                  "[ADDR:]PORT to listen on; another address than 127.0.0.1 only when given")
      ->check(listen_address_validator("--listen"))
      ->capture_default_str();
  cmd->add_option("--rate", a->rate, "Frames per second (default: the recorded timestamps)")
      ->check(above(0.0));
  cmd->add_flag("--loop", a->loop, "Start over at the end (the world cloud is cleared)");
  cmd->add_flag("--quiet", a->quiet, "No messages on stderr");
  cmd->add_flag("--json", a->json, "When stopped (SIGINT/SIGTERM), print one JSON object on stdout");
  cmd->callback([&action, a] { action = [a] { return run(*a); }; });
}

}  // namespace omniprof::cli
