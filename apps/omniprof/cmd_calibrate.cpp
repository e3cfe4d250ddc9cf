// SPDX-License-Identifier: BSD-3-Clause
// `omniprof calibrate mirror|params|mount`: the mirror centre (from a dataset, or live
// while the operator turns the stages), F and b from a target of known width, and the
// sensor's mount on the robot from a drive with turns.
#include <fmt/format.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <numbers>
#include <optional>

#include "commands.hpp"
#include "interruptible.hpp"
#include "number_option.hpp"
#include "omniprof/calibration/calibration_report.hpp"
#include "omniprof/calibration/mirror_center.hpp"
#include "omniprof/calibration/mount_dataset.hpp"
#include "omniprof/calibration/overlay.hpp"
#include "omniprof/calibration/param_estimation.hpp"
#include "omniprof/calibration/target_observations.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/frame_source.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/process.hpp"
#include "omniprof/io/sensor_file.hpp"
#include "target_options.hpp"

namespace omniprof::cli {
namespace {

namespace fs = std::filesystem;

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

// The sensor file a dataset's frames were read with, and the output that must not replace it.
fs::path input_sensor_path(const fs::path& dataset, const std::optional<fs::path>& sensor) {
  if (sensor) return *sensor;
  return fs::exists(dataset / "sensor.yaml") && !fs::exists(dataset / "sensor.json")
             ? dataset / "sensor.yaml"
             : dataset / "sensor.json";
}

void refuse_overwrite(const fs::path& output, const fs::path& input) {
  if (same_file(output, input)) {
    throw ConfigError("output",
                      fmt::format("{} is the input sensor file: write the calibrated sensor to a new file",
                                  output.string()));
  }
}

nlohmann::json rejections_json(const std::vector<FrameRejection>& rejected) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : rejected) list.push_back({{"frame", r.frame}, {"reason", r.reason}});
  return list;
}

// --- mirror ---------------------------------------------------------------------

struct MirrorOptions {
  std::string dataset;
  std::string live;
  std::string overlay;
  std::string output;
  bool json = false;
  MirrorFitSettings fit;
  int frames = 0;
  double duration = 0;
  double interval = 0.2;
};

int mirror_from_dataset(const MirrorOptions& o) {
  const DatasetReader reader(o.dataset);
  MirrorCalibrator calibrator(o.fit);
  DecodeBuffer buffer;
  std::optional<std::size_t> first_used;
  for (std::size_t k = 0; k < reader.size(); ++k) {
    FrameView view;
    try {
      view = reader.read(k, buffer);
    } catch (const FormatError& e) {
      calibrator.reject(reader.info(k).index, e.what());
      continue;
    }
    if (calibrator.add(view, reader.info(k).index).status == MirrorFitStatus::Ok && !first_used)
      first_used = k;
  }
  const MirrorCalibration cal = calibrator.result();
  const SensorConfig& sensor = reader.sensor();
  const AlignmentAdvice advice = alignment_advice(cal.ellipse, sensor.camera.width, sensor.camera.height);
  if (!o.overlay.empty()) write_mirror_overlay(reader.read(*first_used, buffer), cal.ellipse, o.overlay);
  if (!o.output.empty()) {
    refuse_overwrite(o.output, input_sensor_path(o.dataset, std::nullopt));
    SensorConfig out = sensor;
    out.center = cal.ellipse.center;
    save_sensor_config(out, o.output);
  }
  for (const auto& r : cal.rejected)
    fmt::print(stderr, "omniprof: frame {} rejected: {}\n", r.frame, r.reason);
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(ellipse_json(cal.ellipse));
    j["eccentricity"] = cal.eccentricity;
    j["frames_used"] = cal.frames_used;
    j["frames_rejected"] = cal.rejected.size();
    j["rejected"] = rejections_json(cal.rejected);
    j["spread"] = {{"center", {cal.center_std.x(), cal.center_std.y()}},
                   {"axes", {cal.major_std, cal.minor_std}},
                   {"angle_deg", cal.angle_std_deg},
                   {"eccentricity", cal.eccentricity_std}};
    j["rms_residual"] = cal.rms_residual;
    j["offset"] = {advice.offset.x(), advice.offset.y()};
    j["tilt_deg"] = advice.tilt_deg;
    j["advice"] = advice.text;
    if (!o.output.empty()) j["output"] = o.output;
    print_json(j);
  } else {
    fmt::print("Mirror rim from {} frames ({} rejected)\n", cal.frames_used, cal.rejected.size());
    fmt::print("  centre        ({:.3f}, {:.3f}) px   spread ({:.3f}, {:.3f}) px\n", cal.ellipse.center.x(),
               cal.ellipse.center.y(), cal.center_std.x(), cal.center_std.y());
    fmt::print("  axes          {:.3f} x {:.3f} px   spread {:.3f}, {:.3f} px\n", cal.ellipse.major,
               cal.ellipse.minor, cal.major_std, cal.minor_std);
    fmt::print("  angle         {:.2f} deg\n", cal.ellipse.angle_deg);
    fmt::print("  eccentricity  {:.4f}   spread {:.4f}  (tilt {:.2f} deg)\n", cal.eccentricity,
               cal.eccentricity_std, advice.tilt_deg);
    fmt::print("  fit residual  {:.3f} px RMS\n", cal.rms_residual);
    fmt::print("{}\n", advice.text);
  }
  return 0;
}

int mirror_live(const MirrorOptions& o) {
  if (o.frames <= 0 && o.duration <= 0) {
    fmt::print(stderr,
               "omniprof: live alignment until the source ends or is interrupted (Ctrl-C); --frames or "
               "--duration stop it sooner\n");
  }
  const auto source = open_source(o.live);
  const SensorConfig& sensor = source->sensor();
  source->start();
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  auto last_report = t0 - std::chrono::hours(1);
  const auto interval = std::chrono::duration<double>(o.interval);
  int frames = 0;
  int good = 0;
  std::optional<MirrorFrameFit> last_good;
  std::string last_reason;
  for (;;) {
    if (o.frames > 0 && frames >= o.frames) break;
    if (o.duration > 0 && clock::now() - t0 >= std::chrono::duration<double>(o.duration)) break;
    FetchResult r = source->next(std::chrono::milliseconds(500));
    if (r.status == FetchStatus::EndOfStream) break;
    if (r.status == FetchStatus::Lost) {
      fmt::print(stderr, "omniprof: {} lost, waiting for it to come back\n", source->describe());
      continue;
    }
    if (r.status != FetchStatus::Frame) continue;
    ++frames;
    const MirrorFrameFit fit = fit_mirror(r.frame.view(), o.fit);
    const bool last = o.frames > 0 && frames >= o.frames;
    const bool due = clock::now() - last_report >= interval || last;
    if (fit.status == MirrorFitStatus::Ok) {
      ++good;
      last_good = fit;
    } else {
      last_reason = fit.reason;
    }
    if (!due) continue;
    last_report = clock::now();
    if (fit.status == MirrorFitStatus::Ok) {
      const AlignmentAdvice a = alignment_advice(fit.ellipse, r.frame.view().width, r.frame.view().height);
      fmt::print(stderr, "frame {}: {}\n", r.frame.info().index, a.text);
      if (!o.overlay.empty()) write_mirror_overlay(r.frame.view(), fit.ellipse, o.overlay);
    } else {
      fmt::print(stderr, "frame {}: {}\n", r.frame.info().index, fit.reason);
    }
  }
  source->stop();
  if (!last_good) {
    throw CalibrationError(frames == 0 ? "no frame arrived from " + source->describe()
                                       : "no frame showed the mirror rim: " + last_reason);
  }
  const AlignmentAdvice a = alignment_advice(last_good->ellipse, sensor.camera.width, sensor.camera.height);
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(ellipse_json(last_good->ellipse));
    j["frames"] = frames;
    j["frames_used"] = good;
    j["frames_rejected"] = frames - good;
    j["offset"] = {a.offset.x(), a.offset.y()};
    j["tilt_deg"] = a.tilt_deg;
    j["centred"] = a.centred;
    j["square"] = a.square;
    j["advice"] = a.text;
    print_json(j);
  } else {
    fmt::print("{}\n", a.text);
  }
  return 0;
}

void register_mirror(CLI::App* calibrate, Action& action) {
  auto o = std::make_shared<MirrorOptions>();
  auto* cmd =
      calibrate->add_subcommand("mirror", "Mirror centre and rim ellipse from frames of the lit mirror");
  cmd->add_option("DATASET", o->dataset, "Dataset of mirror frames (docs/formats.md)");
  cmd->add_option(
      "--live", o->live,
      "Live alignment from a source URI (aravis:ID, sim:mirror, replay:DATASET): prints the offset, "
      "eccentricity and which way to move, several times a second");
  cmd->add_option("--overlay", o->overlay, "Write the frame with the fitted rim (PNG); live: refreshed");
  cmd->add_option("--output", o->output, "Write the dataset's sensor file with the new mirror.center here");
  cmd->add_option("--threshold", o->fit.threshold, "Grey level above which a pixel is lit mirror")
      ->check(number_in(0.0, 65535.0))
      ->capture_default_str();
  cmd->add_option("--max-residual", o->fit.max_rms_residual,
                  "Reject frames whose rim fits worse (RMS, pixels)")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_option("--frames", o->frames, "Live: stop after this many frames")->check(at_least(1));
  cmd->add_option("--duration", o->duration, "Live: stop after this many seconds")->check(above(0.0));
  cmd->add_option("--interval", o->interval, "Live: seconds between reports (0: every frame)")
      ->check(at_least(0.0))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->callback([&action, o] {
    action = [o] {
      if (o->dataset.empty() == o->live.empty()) {
        throw ConfigError("DATASET", "give either a DATASET or --live SOURCE_URI");
      }
      return o->live.empty() ? mirror_from_dataset(*o) : mirror_live(*o);
    };
  });
}

// --- params ---------------------------------------------------------------------

struct ParamsOptions {
  std::string dataset;
  std::string sensor;
  std::string output;
  double target_length = 0;
  bool json = false;
  TargetOptions target;
  ParamEstimationSettings estimation;
};

int params(const ParamsOptions& o) {
  if (!(o.target_length > 0)) throw ConfigError("target-length", "must be a positive length in metres");
  const std::optional<fs::path> sensor_file =
      o.sensor.empty() ? std::nullopt : std::optional<fs::path>(o.sensor);
  refuse_overwrite(o.output, input_sensor_path(o.dataset, sensor_file));
  DatasetReaderOptions ropts;
  ropts.sensor = sensor_file;
  const DatasetReader reader(o.dataset, ropts);
  const SensorConfig& start = reader.sensor();
  const TargetObservations obs = observe_segments(
      reader, o.target, o.target_length, "target",
      "capture frames in which the laser crosses the whole target, inside the fan and the image");
  const CalibrationReport report =
      calibrate_parameters(start, obs.segments, obs.frames, obs.rejected, o.estimation);
  const ParamEstimate& est = report.estimate;
  const std::vector<FrameRejection>& rejected = report.rejected;
  save_sensor_config(est.sensor, o.output);
  if (est.frames_used < 100) {
    fmt::print(stderr,
               "omniprof: warning: only {} frames used; the paper uses more than 100 at many distances and "
               "directions\n",
               est.frames_used);
  }
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(calibration_report_json(report));
    j["output"] = o.output;
    print_json(j);
  } else {
    fmt::print("Calibrated from {} segments in {} of {} frames ({} rejected), {:.2f} to {:.2f} m\n",
               est.segments_used, est.frames_used, obs.frames, rejected.size(), est.range_min, est.range_max);
    fmt::print("  F  {:10.5f} mm  +- {:.5f}   (start {:.5f}, a = {:.3f} 1/m)\n", est.focal_length * 1e3,
               est.focal_length_sigma * 1e3, start.focal_length * 1e3, 0.25 / est.focal_length);
    fmt::print("  b  {:10.3f} mm  +- {:.3f}     (start {:.3f})\n", est.baseline * 1e3,
               est.baseline_sigma * 1e3, start.baseline * 1e3);
    if (o.estimation.estimate_center) {
      fmt::print("  centre ({:.3f}, {:.3f}) px  +- ({:.3f}, {:.3f})\n", est.center.x(), est.center.y(),
                 est.center_sigma.x(), est.center_sigma.y());
    }
    fmt::print("  F-b correlation {:.3f}; length residual {:.3f} mm RMS; {} iterations\n", est.correlation,
               est.residual * 1e3, est.iterations);
    fmt::print("Range error of the starting parameters:");
    for (const auto& e : est.old_errors) fmt::print("  {:.0f} m: {:+.1f} mm", e.range, e.error * 1e3);
    fmt::print("\nWrote {}\n", o.output);
  }
  return 0;
}

void register_params(CLI::App* calibrate, Action& action) {
  auto o = std::make_shared<ParamsOptions>();
  auto* cmd =
      calibrate->add_subcommand("params", "F and b from frames of a flat target of known width (Ceres)");
  cmd->add_option("DATASET", o->dataset, "Dataset of target frames; its sensor.json is the start")
      ->required();
  cmd->add_option("--target-length", o->target_length, "The target's width along the laser line, metres")
      ->required()
      ->check(above(0.0));
  cmd->add_option("--output", o->output, "Calibrated sensor file to write (never the input)")->required();
  cmd->add_option("--sensor", o->sensor, "Start from this sensor file instead of DATASET/sensor.json");
  cmd->add_flag("--estimate-center", o->estimation.estimate_center,
                "Also refine the mirror centre (needs segments in many directions)");
  cmd->add_option("--min-segments", o->estimation.min_segments, "Fewest usable segments")
      ->check(at_least<std::size_t>(3))
      ->capture_default_str();
  cmd->add_option("--loss-scale", o->estimation.loss_scale, "Huber loss knee, predicted sigmas")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_option("--max-iterations", o->estimation.max_iterations, "Solver iterations before giving up")
      ->check(at_least(1))
      ->capture_default_str();
  add_target_options(cmd, o->target);
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->callback([&action, o] {
    check_target_options(o->target);
    action = [o] { return params(*o); };
  });
}

// --- mount ----------------------------------------------------------------------

struct MountOptions {
  std::string dataset;
  std::string sensor;
  std::string output;
  std::string frames;
  bool json = false;
  MountDatasetOptions run;
};

// "A:B", frames A to B - 1.
FrameRange parse_frames(const std::string& text) {
  FrameRange r;
  const auto colon = text.find(':');
  const char* end = text.data() + text.size();
  const auto a = std::from_chars(text.data(), text.data() + std::min(colon, text.size()), r.begin);
  const auto b = colon == std::string::npos ? a : std::from_chars(text.data() + colon + 1, end, r.end);
  if (colon == std::string::npos || a.ec != std::errc() || a.ptr != text.data() + colon ||
      b.ec != std::errc() || b.ptr != end || r.end <= r.begin) {
    throw ConfigError("frames", fmt::format("'{}' is not a frame range A:B with A < B", text));
  }
  return r;
}

void print_mount(const MountDatasetResult& r, const std::string& output) {
  const MountCalibration& c = r.calibration;
  fmt::print("Mount from {} profiles: {} residuals, RMS {:.3f} -> {:.3f} mm, {} rounds, {:.2f} s\n", r.frames,
             c.residuals, c.rms_before * 1e3, c.rms_after * 1e3, c.rounds, c.seconds);
  for (std::size_t k = 0; k < 6; ++k) {
    const bool angle = k < 3;
    const double unit = angle ? 180.0 / std::numbers::pi : 1e3;
    if (c.determined[k]) {
      fmt::print("  {:<5}  {:+9.4f} {} +- {:.4f}\n", kMountParameters[k], c.correction(k) * unit,
                 angle ? "deg" : "mm ", c.sigma(static_cast<int>(k)) * unit);
    } else {
      fmt::print("  {:<5}  held: this drive does not determine it (kept at the start)\n",
                 kMountParameters[k]);
    }
  }
  const Eigen::Vector3d& t = c.base_sensor.translation();
  const Eigen::Quaterniond q(c.base_sensor.linear());
  fmt::print(
      "  mount translation ({:.4f}, {:.4f}, {:.4f}) m, rotation (w, x, y, z) ({:.6f}, {:.6f}, {:.6f}, "
      "{:.6f})\n",
      t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z());
  fmt::print("Wrote {}\n", output);
}

int mount(const MountOptions& o) {
  const std::optional<fs::path> sensor_file =
      o.sensor.empty() ? std::nullopt : std::optional<fs::path>(o.sensor);
  refuse_overwrite(o.output, input_sensor_path(o.dataset, sensor_file));
  MountDatasetOptions run = o.run;
  run.dataset = o.dataset;
  run.sensor = sensor_file;
  if (!o.frames.empty()) run.frames = parse_frames(o.frames);
  run.calibration.threads = std::max(1, run.threads);
  // SIGINT/SIGTERM/SIGHUP end the extraction at the next frame or the solve at its next
  // round, with nothing written (docs/reliability.md).
  run.calibrating = [](std::size_t profiles) {
    fmt::print(stderr, "calibrating the mount from {} profiles\n", profiles);
  };
  std::optional<MountDatasetResult> result;
  const auto interrupted = run_interruptible([&](const std::atomic<bool>& stop) {
    run.stop = &stop;
    result = calibrate_mount_dataset(run);
  });
  if (interrupted) return *interrupted;
  const MountDatasetResult& r = *result;
  save_sensor_config(r.sensor, o.output);
  if (o.json) {
    nlohmann::json j = nlohmann::json::parse(mount_calibration_json(r.calibration));
    j["frames"] = r.frames;
    j["output"] = o.output;
    print_json(j);
  } else {
    print_mount(r, o.output);
  }
  return 0;
}

void register_mount(CLI::App* calibrate, Action& action) {
  auto o = std::make_shared<MountOptions>();
  auto* cmd = calibrate->add_subcommand(
      "mount", "The sensor's mount (lever arm, bore-sight) from a drive with turns past flat surfaces");
  cmd->add_option("DATASET", o->dataset, "Dataset of the drive, with odometry; its sensor file is the start")
      ->required();
  cmd->add_option("--output", o->output, "Sensor file with the new mount to write (never the input)")
      ->required();
  cmd->add_option("--sensor", o->sensor, "Start from this sensor file's mount instead of the dataset's");
  cmd->add_option("--frames", o->frames, "Only frames A to B - 1 (A:B)");
  cmd->add_option("--threads", o->run.threads, "Worker threads (0: one per core)")
      ->check(number_in(0, kMaxProcessThreads))
      ->capture_default_str();
  cmd->add_option("--point-stride", o->run.point_stride, "Every n-th point of a profile is used")
      ->check(at_least(1))
      ->capture_default_str();
  cmd->add_option("--min-gap", o->run.calibration.min_gap,
                  "Surfaces are built from profiles at least this many frames from a point's own")
      ->check(at_least(1))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->callback([&action, o] { action = [o] { return mount(*o); }; });
}

}  // namespace

void register_calibrate(CLI::App& app, Action& action) {
  auto* calibrate = app.add_subcommand("calibrate", "Calibration: mirror centre, then F and b; the mount");
  calibrate->require_subcommand(1);
  register_mirror(calibrate, action);
  register_params(calibrate, action);
  register_mount(calibrate, action);
}

}  // namespace omniprof::cli
