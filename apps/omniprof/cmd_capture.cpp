// SPDX-License-Identifier: BSD-3-Clause
// `omniprof capture SOURCE --output DATASET`: the command line over the Instrument
// (acquisition): options parsed, the parts composed, the progress and report printed.
// docs/capture.md.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "capture_live.hpp"
#include "commands.hpp"
#include "listen_option.hpp"
#include "number_option.hpp"
#include "omniprof/acquisition/acquisition_options.hpp"
#include "omniprof/acquisition/exposure_options.hpp"
#include "omniprof/acquisition/instrument.hpp"
#include "omniprof/aravis/camera_line_laser.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/laser/laser_group_switch.hpp"
#include "omniprof/laser/shutdown_signals.hpp"
#include "omniprof/odometry/odometry_pose_feed.hpp"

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
  std::string mcap;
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
  std::string exposure;
  double exposure_target = 0;
  std::string exposure_range;
};

/// Splits the URI's scheme; open_source() merges the options after '?' over `options`.
std::string scheme_of(const std::string& uri) { return uri.substr(0, uri.find(':')); }

/// --set, --mode and --rate as source options (the config file's come under them).
SourceOptions source_overrides(const CaptureArgs& a) {
  SourceOptions options;
  for (const std::string& kv : a.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set", "'" + kv + "' is not KEY=VALUE");
    options[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  const std::string scheme = scheme_of(a.source);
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
  return options;
}

std::string laser_text(const LaserSwitchStatus& s) {
  if (s.lasers == 0) return {};
  if (!s.error.empty()) return fmt::format("laser ERROR ({})", s.error);
  std::string text = s.emitting == 0 ? "laser off" : fmt::format("laser ON {}/{}", s.emitting, s.lasers);
  if (s.faults > 0) text += fmt::format(" FAULT {}/{}", s.faults, s.lasers);
  if (s.interlocks_open > 0) text += fmt::format(" INTERLOCK OPEN {}/{}", s.interlocks_open, s.lasers);
  return text;
}

std::string odometry_text(const OdometryFeedHealth& now, const std::optional<OdometryFeedHealth>& last) {
  const PoseFeedHealth& h = now.feed;
  const double rate = last && now.at_ns > last->at_ns ? static_cast<double>(h.samples - last->feed.samples) *
                                                            1e9 / static_cast<double>(now.at_ns - last->at_ns)
                                                      : 0.0;
  const std::string age = h.last_receive_ns
                              ? fmt::format("{} ms", (now.at_ns - *h.last_receive_ns) / 1'000'000)
                              : std::string("-");
  return fmt::format("odom {:.1f} Hz  age {}  matched {}  unmatched {}  gaps {}{}", rate, age, h.matched,
                     h.unmatched, h.gaps, h.connected ? "" : "  ODOMETRY DOWN");
}

std::string exposure_text(const CaptureStats& s) {
  if (s.exposure.exposure_us <= 0) return "";
  std::string text = fmt::format("  exposure {:.0f} us", s.exposure.exposure_us);
  if (s.exposure.gain_db != 0) text += fmt::format(" {:+.1f} dB", s.exposure.gain_db);
  if (s.exposure_searching) text += " (searching for the line)";
  return text;
}

/// The config file's "exposure" object, then the command line over it.
ExposureControlConfig exposure_config(const CaptureArgs& a) {
  ExposureControlConfig c;
  if (!a.config.empty()) c = load_exposure_config(a.config);
  if (!a.exposure.empty()) c.mode = parse_exposure_mode(a.exposure, "--exposure");
  if (a.exposure_target > 0) c.target = a.exposure_target;
  if (!a.exposure_range.empty()) parse_exposure_range(a.exposure_range, c);
  validate(c);
  if (c.mode != ExposureMode::Off && a.no_extract) {
    throw ConfigError("--exposure", "the exposure loop measures the extracted line (drop --no-extract)");
  }
  return c;
}

std::string progress_line(const InstrumentHealth& now, const InstrumentHealth& last) {
  const CaptureStats& s = now.capture;
  const double dt = s.elapsed_s - last.capture.elapsed_s;
  const double fps = dt > 0 ? static_cast<double>(s.frames - last.capture.frames) / dt : 0;
  const double mbps = dt > 0 ? static_cast<double>(s.bytes - last.capture.bytes) / dt / 1e6 : 0;
  std::string line = fmt::format(
      "{:.1f} fps  {} frames  {} profiles  {} points  dropped {}  incomplete {}  underruns {}  disk {:.1f} "
      "MB/s{}{}",
      fps, s.frames, s.profiles, s.points, s.source.dropped, s.incomplete, s.source.underruns, mbps,
      exposure_text(s),
      s.gaps.empty() || s.gaps.back().resumed_host_ns != 0 ? "" : "  CAMERA LOST, reconnecting");
  if (now.laser) line += "  " + laser_text(now.laser->status);
  if (now.odometry) line += "  " + odometry_text(*now.odometry, last.odometry);
  return line;
}

InstrumentOptions instrument_options(const CaptureArgs& a) {
  InstrumentOptions o;
  CaptureOptions& co = o.capture;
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
  if (!a.mcap.empty()) {
    if (a.no_extract) throw ConfigError("--mcap", "needs extraction (drop --no-extract)");
    co.mcap = a.mcap;
  }
  co.max_lost_s = a.lost_timeout;
  co.exposure = exposure_config(a);
  if (!a.quiet)
    o.warning = [](const std::string& message) { fmt::print(stderr, "omniprof: warning: {}\n", message); };
  return o;
}

/// The progress line on stderr: rewritten in place on a terminal, one line each otherwise.
std::function<void(const InstrumentHealth&)> progress_printer() {
  const bool tty = isatty(STDERR_FILENO) != 0;
  auto last = std::make_shared<InstrumentHealth>();
  return [tty, last](const InstrumentHealth& h) {
    const std::string line = progress_line(h, *last);
    if (tty) {
      fmt::print(stderr, "\r{:<180}", line);
    } else {
      fmt::print(stderr, "{}\n", line);
    }
    std::fflush(stderr);
    *last = h;
  };
}

int report(const CaptureArgs& a, const InstrumentHealth& h) {
  const CaptureStats& s = h.capture;
  if (a.json) {
    print_json(nlohmann::json::parse(health_json(h)));
  } else if (!a.quiet) {
    fmt::print(
        stderr,
        "{} frames ({} incomplete, {} dropped) in {:.1f} s, {:.1f} fps, {} profiles, {} points -> {}\n",
        s.frames, s.incomplete, s.source.dropped, s.elapsed_s, capture_fps(s), s.profiles, s.points,
        a.output);
  }
  if (!s.error.empty()) {
    std::cerr << "omniprof: error: recording stopped: " << s.error << "; the " << s.frames
              << " frames recorded before it are intact in " << a.output << '\n';
    return 1;
  }
  return 0;
}

int run(const CaptureArgs& a) {
  // A file-size limit must fail the write, not kill the process.
  std::signal(SIGXFSZ, SIG_IGN);
  if (!a.odometry.empty() && a.no_extract) {
    throw ConfigError("--odometry",
                      "frames are matched to odometry as they are extracted (drop --no-extract)");
  }
  InstrumentOptions options = instrument_options(a);
  // Declared before the signal watcher, so that it outlives it: the watcher's action may be
  // switching the lasers off when the watcher is torn down.
  std::unique_ptr<Instrument> instrument;
  std::atomic<Instrument*> to_stop{nullptr};
  std::atomic<int> signalled{0};
  // SIGINT/SIGTERM/SIGHUP: lasers off at once (on the watcher thread), then an orderly stop.
  // Installed first: opening a source can take a while.
  ShutdownSignals signals([&](int signal) {
    signalled.store(signal);
    if (Instrument* i = to_stop.load()) i->request_stop(ShutdownSignals::name(signal));
  });
  register_camera_line_laser();
  std::unique_ptr<FrameSource> source = open_capture_source(a.source, a.config, source_overrides(a));
  std::unique_ptr<LaserSwitch> lasers;
  if (!a.lasers.empty()) lasers = std::make_unique<LaserGroupSwitch>(a.lasers, source.get());
  std::unique_ptr<PoseFeed> odometry;
  if (!a.odometry.empty()) {
    odometry =
        std::make_unique<OdometryPoseFeed>(a.odometry, std::chrono::milliseconds(a.odometry_latency_ms));
  }
  instrument = std::make_unique<Instrument>(std::move(source), std::move(lasers), std::move(odometry));
  to_stop.store(instrument.get());
  // A signal while opening: the capture ends at once, lasers never on.
  if (const int signal = signalled.load()) instrument->request_stop(ShutdownSignals::name(signal));
  std::optional<CaptureLive> live;
  if (!a.serve.empty()) {
    if (a.no_extract)
      throw ConfigError("--serve", "the live view shows extracted profiles (drop --no-extract)");
    live.emplace(a.serve, instrument->source().sensor());
    live->attach(options.capture);
    if (!a.quiet) fmt::print(stderr, "omniprof: live view at {}\n", live->url());
  }
  std::function<void(const InstrumentHealth&)> print;
  if (!a.quiet) print = progress_printer();
  if (print || live) {
    options.progress = [&live, print](const InstrumentHealth& h) {
      if (print) print(h);
      if (live) live->status(h);
    };
  }
  const InstrumentHealth health = instrument->capture(options);
  if (!a.quiet && isatty(STDERR_FILENO) != 0) fmt::print(stderr, "\n");
  return report(a, health);
}

}  // namespace

void register_capture(CLI::App& app, Action& action) {
  auto a = std::make_shared<CaptureArgs>();
  auto* cmd = app.add_subcommand("capture",
                                 "Record a camera, the virtual sensor or a dataset into a dataset, "
                                 "extracting profiles live");
  cmd->add_option("SOURCE", a->source,
                  "aravis:<device id, serial or IP>, sim:<scene>, replay:<dataset>; options after '?' "
                  "(aravis:192.168.10.2?exposure_us=500&pixel_format=Mono12Packed)")
      ->required();
  cmd->add_option("--output,-o", a->output, "Dataset folder to create")->required();
  cmd->add_option("--frames", a->frames, "Stop after N frames")->check(at_least<std::uint64_t>(1));
  cmd->add_option("--duration", a->duration, "Stop after S seconds")->check(above(0.0));
  cmd->add_option("--config", a->config,
                  "Sensor file (JSON or YAML) plus an \"acquisition\" object of source options");
  cmd->add_option("--mode", a->mode,
                  "Trigger mode (aravis): free-run, software or hardware (encoder on Line1)")
      ->check(CLI::IsMember({"free-run", "software", "hardware"}));
  cmd->add_option("--rate", a->rate,
                  "Profiles per second: free-run frame rate, software trigger rate, sim pacing")
      ->check(above(0.0));
  cmd->add_option("--format", a->format, "Frame storage: raw (frames.raw, fastest), png, pgm or tiff")
      ->capture_default_str();
  cmd->add_option("--cloud", a->cloud,
                  "Also write the point cloud (.obj, .ply, .pcd, .las or .mcap for ROS 2)");
  cmd->add_option("--mcap", a->mcap,
                  "Also record for ROS 2: an .mcap of PointCloud2 profiles and TF (docs/formats.md)");
  // Repeatable options take one value per occurrence, so a SOURCE after them stays SOURCE.
  cmd->add_option("--set", a->sets, "Source option KEY=VALUE (repeatable), overriding the config file")
      ->allow_extra_args(false);
  cmd->add_option(
         "--laser", a->lasers,
         "Laser switched on only while acquiring (repeatable: several act as one group): "
         "serial:/dev/ttyUSB0?protocol=cube|obis, usb:VID:PID[?line=N], camera-line:Line2[?mode=level]")
      ->allow_extra_args(false);
  cmd->add_option("--odometry", a->odometry,
                  "Live odometry the frames are matched to: tcp://HOST:PORT, udp://[ADDR]:PORT, "
                  "serial:DEV?mm_per_tick=M (encoder), csv:FILE; options sync_ms (T_s), clock, format");
  cmd->add_option("--odometry-latency", a->odometry_latency_ms,
                  "How long past a frame's time plus T_s it may wait for odometry in flight, ms")
      ->check(number_in(0, 10000))
      ->capture_default_str();
  cmd->add_option("--lost-timeout", a->lost_timeout,
                  "Give up (error, lasers off) when the camera stays lost this long, s; 0 = never")
      ->check(at_least(0.0))
      ->capture_default_str();
  cmd->add_option("--serve", a->serve,
                  "Live view (page and Foxglove WebSocket) on [ADDR:]PORT (docs/live.md)")
      ->check(listen_address_validator("--serve"));
  cmd->add_option("--exposure", a->exposure,
                  "Exposure control: off (the camera's setting), auto (closed loop on the line), multiple "
                  "(a cycle of exposures merged per ray); docs/capture.md")
      ->check(CLI::IsMember({"off", "auto", "multiple"}));
  cmd->add_option("--exposure-target", a->exposure_target,
                  "Auto: line level wanted, fraction of full scale (0.85)")
      ->check(CLI::Range(0.01, 1.0));
  cmd->add_option("--exposure-range", a->exposure_range,
                  "MIN:MAX exposure in microseconds the loop or the cycle stays within (10:100000; the "
                  "frame period caps MAX)");
  cmd->add_flag("--no-extract", a->no_extract, "Record only, no live extraction");
  cmd->add_flag("--overwrite", a->overwrite, "Replace the frames of an existing dataset in the folder");
  cmd->add_flag("--quiet", a->quiet, "No progress line on stderr");
  cmd->add_flag("--json", a->json, "Print one JSON object on stdout");
  cmd->callback([&action, a] { action = [a] { return run(*a); }; });
}

}  // namespace omniprof::cli
