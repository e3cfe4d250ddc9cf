// `omniprof capture SOURCE --output DATASET`: live acquisition into a dataset with
// extraction (and optionally the cloud) while recording. docs/capture.md.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "capture_lasers.hpp"
#include "capture_live.hpp"
#include "capture_odometry.hpp"
#include "commands.hpp"
#include "listen_option.hpp"
#include "omniprof/acquisition/acquisition_options.hpp"
#include "omniprof/aravis/aravis_source.hpp"
#include "omniprof/aravis/camera_line_laser.hpp"
#include "omniprof/acquisition/capture_session.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/laser/shutdown_signals.hpp"
#include "omniprof/sim/sim_source.hpp"

namespace omniprof::cli {
namespace {

struct CaptureArgs {
  std::string source;
  std::string output;
  std::uint64_t frames = 0;
  double duration = 0;
  std::string config;
  std::string mode;
  double rate = 0;
  std::string format = "raw";
  std::string cloud;
  std::vector<std::string> sets;
  bool no_extract = false;
  bool overwrite = false;
  bool quiet = false;
  bool json = false;
  std::vector<std::string> lasers;
  std::string odometry;
  int odometry_latency_ms = 100;
  double lost_timeout = 30;
  std::string serve;
};

/// Splits the URI's scheme; open_source() merges the options after '?' over `options`.
std::string scheme_of(const std::string& uri) { return uri.substr(0, uri.find(':')); }

std::string progress_line(const CaptureStats& s, const CaptureStats& last, double dt) {
  const double fps = dt > 0 ? static_cast<double>(s.frames - last.frames) / dt : 0;
  const double mbps = dt > 0 ? static_cast<double>(s.bytes - last.bytes) / dt / 1e6 : 0;
  return fmt::format("{:.1f} fps  {} frames  {} profiles  {} points  dropped {}  incomplete {}  underruns {}  "
                     "disk {:.1f} MB/s{}",
                     fps, s.frames, s.profiles, s.points, s.source.dropped, s.incomplete, s.source.underruns, mbps,
                     s.gaps.empty() || s.gaps.back().resumed_host_ns != 0 ? "" : "  CAMERA LOST, reconnecting");
}

int run(const CaptureArgs& a) {
  // A file-size limit must fail the write, not kill the process.
  std::signal(SIGXFSZ, SIG_IGN);
  if (!a.odometry.empty() && a.no_extract) {
    throw ConfigError("--odometry", "frames are matched to odometry as they are extracted (drop --no-extract)");
  }
  // Declared before the signal watcher, so that they outlive it: the watcher's action may be
  // switching the lasers off when the watcher is torn down.
  std::unique_ptr<FrameSource> source;
  std::optional<CaptureLasers> lasers;
  std::optional<CaptureOdometry> odometry;
  std::atomic<CaptureLasers*> lasers_to_stop{nullptr};
  std::atomic<bool> stop{false};
  // SIGINT/SIGTERM: lasers off at once (on the watcher thread), then an orderly stop.
  // Installed first: opening a source can take a while.
  ShutdownSignals signals([&](int signal) {
    if (CaptureLasers* l = lasers_to_stop.load()) l->emergency_off(signal == SIGINT ? "SIGINT" : "SIGTERM");
    stop.store(true);
  });
  register_camera_line_laser();
  const std::string scheme = scheme_of(a.source);
  SourceOptions options;
  if (!a.config.empty()) {
    options = load_acquisition_options(a.config);
    if (scheme == "aravis") options["sensor"] = a.config;  // the sensor keys live in the same file
  }
  for (const std::string& kv : a.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set", "'" + kv + "' is not KEY=VALUE");
    options[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  if (scheme == "aravis") {
    if (!a.mode.empty()) options["trigger"] = a.mode;
    if (a.rate > 0) options["frame_rate"] = fmt::format("{}", a.rate);
  } else {
    if (!a.mode.empty() && a.mode != "free-run") {
      throw ConfigError("--mode", "only aravis: sources have trigger modes");
    }
    if (a.rate > 0) {
      if (scheme != "sim") throw ConfigError("--rate", "replay: plays back as fast as it is read");
      options["rate"] = fmt::format("{}", a.rate);
    }
  }

  CaptureOptions co;
  co.output = a.output;
  co.format = parse_image_format(a.format);
  co.overwrite = a.overwrite;
  co.max_frames = a.frames;
  co.max_duration_s = a.duration;
  co.extract = !a.no_extract;
  if (!a.cloud.empty()) {
    if (a.no_extract) throw ConfigError("--cloud", "needs extraction (drop --no-extract)");
    co.cloud = a.cloud;
  }
  co.stop = &stop;
  co.max_lost_s = a.lost_timeout;

  source = open_source(a.source, options);
  if (const auto* sim = dynamic_cast<const SimSource*>(source.get())) co.odometry = sim->virtual_sensor().odometry();
  if (!a.lasers.empty()) {
    lasers.emplace(a.lasers, source.get());
    lasers_to_stop.store(&*lasers);
    co.acquisition_started = [&] {
      if (!stop.load()) lasers->start();  // a signal while opening: the capture ends at once, lasers off
    };
    co.acquisition_stopped = [&] { lasers->stop(); };
  }
  if (!a.odometry.empty()) {
    odometry.emplace(a.odometry, std::chrono::milliseconds(a.odometry_latency_ms));
    // Frames before the link is synchronised could only be flagged: give it a moment.
    if (!odometry->wait_ready(std::chrono::seconds(3)) && !a.quiet) {
      fmt::print(stderr, "omniprof: warning: no synchronised odometry from {} yet ({}); frames are flagged "
                         "until it comes\n", odometry->source().describe(), odometry->progress_text());
    }
    co.pose_for_frame = [&](const FrameInfo& info) { return odometry->pose_for(info); };
  }

  const bool tty = isatty(STDERR_FILENO) != 0;
  CaptureStats last;
  if (!a.quiet) {
    co.progress = [&](const CaptureStats& s) {
      std::string line = progress_line(s, last, s.elapsed_s - last.elapsed_s);
      if (lasers) line += "  " + lasers->progress_text();
      if (odometry) line += "  " + odometry->progress_text();
      if (tty) {
        fmt::print(stderr, "\r{:<180}", line);
      } else {
        fmt::print(stderr, "{}\n", line);
      }
      std::fflush(stderr);
      last = s;
    };
  }
  std::optional<CaptureLive> live;
  if (!a.serve.empty()) {
    if (a.no_extract) throw ConfigError("--serve", "the live view shows extracted profiles (drop --no-extract)");
    live.emplace(a.serve, source->sensor(), !a.lasers.empty());
    live->attach(co);
    if (!a.quiet) fmt::print(stderr, "omniprof: live view at {}\n", live->url());
  }
  CaptureStats s = run_capture(*source, co);
  if (!a.quiet && tty) fmt::print(stderr, "\n");
  // What the devices did goes into the dataset too, whatever ended the capture.
  const auto keep_error = [&s](const std::string& message) {
    if (s.error.empty()) s.error = message;
  };
  if (lasers) {
    if (!lasers->error().empty()) keep_error(lasers->error());
    try {
      lasers->write(a.output);
    } catch (const Error& e) {
      keep_error(e.what());
    }
  }
  if (odometry) {
    try {
      odometry->write(a.output);
    } catch (const Error& e) {
      keep_error(e.what());
    }
  }

  const double fps = s.elapsed_s > 0 && s.frames > 1 ? static_cast<double>(s.frames - 1) / s.elapsed_s : 0;
  if (a.json) {
    nlohmann::json gaps = nlohmann::json::array();
    for (const SourceGap& g : s.gaps) {
      gaps.push_back({{"lost_host_ns", g.lost_host_ns}, {"resumed_host_ns", g.resumed_host_ns},
                      {"last_index", g.last_index}, {"next_index", g.next_index}});
    }
    nlohmann::json doc = {{"frames", s.frames},
                          {"dropped", s.source.dropped},
                          {"incomplete", s.incomplete},
                          {"profiles", s.profiles},
                          {"points", s.points},
                          {"fps", fps},
                          {"elapsed_s", s.elapsed_s},
                          {"bytes", s.bytes},
                          {"completed", s.source.completed},
                          {"missing_packets", s.source.missing_packets},
                          {"underruns", s.source.underruns},
                          {"reconnects", s.source.reconnects},
                          {"unposed", s.unposed},
                          {"queue_high_water", s.queue_high_water},
                          {"spilled", s.spilled},
                          {"behind_high_water", s.behind_high_water},
                          {"gaps", gaps},
                          {"stopped", s.stopped},
                          {"source", source->describe()},
                          {"output", a.output}};
    if (lasers) doc["laser"] = lasers->json();
    if (odometry) doc["odometry"] = odometry->json();
    if (!s.error.empty()) doc["error"] = s.error;
    print_json(doc);
  } else if (!a.quiet) {
    fmt::print(stderr, "{} frames ({} incomplete, {} dropped) in {:.1f} s, {:.1f} fps, {} profiles, {} points -> {}\n",
               s.frames, s.incomplete, s.source.dropped, s.elapsed_s, fps, s.profiles, s.points, a.output);
  }
  if (!s.error.empty()) {
    std::cerr << "omniprof: error: recording stopped: " << s.error << "; the " << s.frames
              << " frames recorded before it are intact in " << a.output << '\n';
    return 1;
  }
  return 0;
}

}  // namespace

void register_capture(CLI::App& app, Action& action) {
  auto a = std::make_shared<CaptureArgs>();
  auto* cmd = app.add_subcommand("capture", "Record a camera, the virtual sensor or a dataset into a dataset, "
                                            "extracting profiles live");
  cmd->add_option("SOURCE", a->source,
                  "aravis:<device id, serial or IP>, sim:<scene>, replay:<dataset>; options after '?' "
                  "(aravis:192.168.10.2?exposure_us=500&pixel_format=Mono12Packed)")
      ->required();
  cmd->add_option("--output,-o", a->output, "Dataset folder to create")->required();
  cmd->add_option("--frames", a->frames, "Stop after N frames");
  cmd->add_option("--duration", a->duration, "Stop after S seconds");
  cmd->add_option("--config", a->config,
                  "Sensor file (JSON or YAML) plus an \"acquisition\" object of source options");
  cmd->add_option("--mode", a->mode, "Trigger mode (aravis): free-run, software or hardware (encoder on Line1)")
      ->check(CLI::IsMember({"free-run", "software", "hardware"}));
  cmd->add_option("--rate", a->rate, "Profiles per second: free-run frame rate, software trigger rate, sim pacing")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--format", a->format, "Frame storage: raw (frames.raw, fastest), png, pgm or tiff")
      ->capture_default_str();
  cmd->add_option("--cloud", a->cloud, "Also write the point cloud (.obj, .ply or .pcd)");
  // Repeatable options take one value per occurrence, so a SOURCE after them stays SOURCE.
  cmd->add_option("--set", a->sets, "Source option KEY=VALUE (repeatable), overriding the config file")
      ->allow_extra_args(false);
  cmd->add_option("--laser", a->lasers,
                  "Laser switched on only while acquiring (repeatable: several act as one group): "
                  "serial:/dev/ttyUSB0?protocol=cube|obis, usb:VID:PID[?line=N], camera-line:Line2[?mode=level]")
      ->allow_extra_args(false);
  cmd->add_option("--odometry", a->odometry,
                  "Live odometry the frames are matched to: tcp://HOST:PORT, udp://[ADDR]:PORT, "
                  "serial:DEV?mm_per_tick=M (encoder), csv:FILE; options sync_ms (T_s), clock, format");
  cmd->add_option("--odometry-latency", a->odometry_latency_ms,
                  "How long past a frame's time plus T_s it may wait for odometry in flight, ms")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  cmd->add_option("--lost-timeout", a->lost_timeout,
                  "Give up (error, lasers off) when the camera stays lost this long, s; 0 = never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--serve", a->serve, "Live view (page and Foxglove WebSocket) on [ADDR:]PORT (docs/live.md)")
      ->check(listen_address_validator("--serve"));
  cmd->add_flag("--no-extract", a->no_extract, "Record only, no live extraction");
  cmd->add_flag("--overwrite", a->overwrite, "Replace the frames of an existing dataset in the folder");
  cmd->add_flag("--quiet", a->quiet, "No progress line on stderr");
  cmd->add_flag("--json", a->json, "Print one JSON object on stdout");
  cmd->callback([&action, a] { action = [a] { return run(*a); }; });
}

}  // namespace omniprof::cli
