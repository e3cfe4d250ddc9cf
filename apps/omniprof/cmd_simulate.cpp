// SPDX-License-Identifier: BSD-3-Clause
// `omniprof simulate`: a docs/formats.md dataset (plus truth.json) from the virtual sensor.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "number_option.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/dataset_writer.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/io/staged_folder.hpp"
#include "omniprof/laser/shutdown_signals.hpp"
#include "omniprof/sim/virtual_sensor.hpp"
#include "progress_line.hpp"

namespace omniprof::cli {
namespace {

struct SimulateOptions {
  std::string scene;
  std::string output;
  std::string config;
  std::string format = "png";
  std::string conditions = "clean";
  int frames = 0;
  std::uint64_t seed = 1;
  int bit_depth = 8;
  double read_noise = -1;
  bool overwrite = false;
  bool json = false;
};

// Renders on a worker thread while the caller encodes and writes, through a few
// reused buffers.
class RenderPipeline {
 public:
  RenderPipeline(VirtualSensor& sensor, std::size_t buffers) : sensor_(sensor) {
    for (std::size_t i = 0; i < buffers; ++i) free_.emplace_back(sensor.frame_bytes());
    worker_ = std::thread([this] { run(); });
  }
  ~RenderPipeline() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    worker_.join();
  }
  RenderPipeline(const RenderPipeline&) = delete;
  RenderPipeline& operator=(const RenderPipeline&) = delete;

  /// The next rendered frame in order; rethrows a rendering error.
  std::vector<std::uint8_t> take() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return !ready_.empty() || error_; });
    if (ready_.empty()) std::rethrow_exception(error_);
    std::vector<std::uint8_t> frame = std::move(ready_.front());
    ready_.pop_front();
    return frame;
  }
  void give_back(std::vector<std::uint8_t> buffer) {
    {
      const std::lock_guard lock(mutex_);
      free_.push_back(std::move(buffer));
    }
    changed_.notify_all();
  }

 private:
  void run() {
    const std::ptrdiff_t stride = sensor_.sensor().camera.width * (sensor_.bit_depth() == 8 ? 1 : 2);
    for (std::size_t k = 0; k < sensor_.frame_count(); ++k) {
      std::vector<std::uint8_t> buffer;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [this] { return !free_.empty() || stop_; });
        if (stop_) return;
        buffer = std::move(free_.back());
        free_.pop_back();
      }
      try {
        sensor_.render(k, buffer.data(), stride);
      } catch (...) {
        const std::lock_guard lock(mutex_);
        error_ = std::current_exception();
        changed_.notify_all();
        return;
      }
      {
        const std::lock_guard lock(mutex_);
        ready_.push_back(std::move(buffer));
      }
      changed_.notify_all();
    }
  }

  VirtualSensor& sensor_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<std::uint8_t>> free_;
  std::deque<std::vector<std::uint8_t>> ready_;
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread worker_;
};

int run_simulate(const SimulateOptions& o) {
  // A file-size limit must fail the write (and the staged folder be removed), not kill us.
  std::signal(SIGXFSZ, SIG_IGN);
  // The preset first: the scene file and the flags override single values of it.
  SimulationConfig config = default_simulation_config(o.scene);
  apply_conditions_preset(config, o.conditions);
  if (!o.config.empty()) apply_simulation_file(config, o.config);
  if (o.frames > 0) config.frames = o.frames;
  config.seed = o.seed;
  config.render.bit_depth = o.bit_depth;
  if (o.read_noise >= 0) config.render.read_noise = o.read_noise;
  DatasetWriterOptions writer_options;
  writer_options.format = parse_image_format(o.format);

  const auto t0 = std::chrono::steady_clock::now();
  VirtualSensor sensor(config);
  // Written beside the output and renamed onto it at the end: a full disk or Ctrl-C
  // leaves no half dataset (and an old one stays until the new one is whole).
  StagedFolder folder(o.output, o.overwrite);
  DatasetWriter writer(folder.path(), sensor.sensor(), writer_options);
  const std::vector<PoseSample> odometry = sensor.odometry();
  if (!odometry.empty()) writer.write_odometry(odometry);
  // SIGINT/SIGTERM/SIGHUP end the run at the next frame; the staged folder goes with it.
  std::atomic<bool> stop{false};
  const ShutdownSignals signals([&stop](int) { stop.store(true); });
  {
    // On a terminal only, like process: a script's stderr stays for errors.
    std::optional<ProgressLine> progress;
    if (::isatty(STDERR_FILENO) != 0) progress.emplace();
    RenderPipeline pipeline(sensor, 3);
    const int bpp = sensor.bit_depth() == 8 ? 1 : 2;
    for (std::size_t k = 0; k < sensor.frame_count(); ++k) {
      if (stop.load()) {
        fmt::print(stderr, "\nomniprof: {}: interrupted after {} of {} frames; no dataset written\n",
                   ShutdownSignals::name(signals.signal()), k, sensor.frame_count());
        return 128 + signals.signal();
      }
      std::vector<std::uint8_t> pixels = pipeline.take();
      const FrameView view{pixels.data(),
                           sensor.sensor().camera.width,
                           sensor.sensor().camera.height,
                           sensor.sensor().camera.width * bpp,
                           sensor.pixel_format(),
                           sensor.bit_depth()};
      writer.write_frame(view, sensor.frame_info(k));
      pipeline.give_back(std::move(pixels));
      if (progress) {
        progress->update(k + 1, sensor.frame_count(), [&] {
          const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          return fmt::format("frames {}/{}  {:.1f} frames/s", k + 1, sensor.frame_count(),
                             static_cast<double>(k + 1) / std::max(seconds, 1e-9));
        });
      }
    }
  }
  write_file_atomically(folder.path() / "truth.json", sensor.truth_json());
  if (sensor.moving()) write_odometry_csv(folder.path() / "truth_trajectory.csv", sensor.true_trajectory());
  writer.close();
  folder.commit();
  const std::filesystem::path truth = std::filesystem::path(o.output) / "truth.json";
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (o.json) {
    print_json({{"scene", config.scene},
                {"output", o.output},
                {"frames", sensor.frame_count()},
                {"format", o.format},
                {"bit_depth", sensor.bit_depth()},
                {"seed", config.seed},
                {"conditions", o.conditions},
                {"odometry_samples", odometry.size()},
                {"truth", truth.string()},
                {"seconds", seconds}});
  } else {
    fmt::print("{}: {} frames of '{}' ({}-bit {}), {} odometry samples, truth in {} ({:.1f} s)\n", o.output,
               sensor.frame_count(), config.scene, sensor.bit_depth(), o.format, odometry.size(),
               truth.string(), seconds);
  }
  return 0;
}

}  // namespace

void register_simulate(CLI::App& app, Action& action) {
  auto opts = std::make_shared<SimulateOptions>();
  auto* cmd =
      app.add_subcommand("simulate", "Write a dataset (and its ground truth) from the virtual sensor");
  cmd->add_option("scene", opts->scene, "corridor, lcorridor, pipe, board, strips or mirror")
      ->required()
      ->check(CLI::IsMember(simulation_scenes()));
  cmd->add_option("--output,-o", opts->output, "Dataset folder to create")->required();
  cmd->add_option("--frames", opts->frames, "Number of frames (default: the scene's own)")
      ->check(number_in(1, 1000000));
  cmd->add_option("--seed", opts->seed, "Noise seed")
      ->check(any_number<std::uint64_t>())
      ->capture_default_str();
  cmd->add_option("--config", opts->config, "Scene JSON file (docs/simulation.md)")->check(CLI::ExistingFile);
  cmd->add_option("--bit-depth", opts->bit_depth, "8, 12 or 16")
      ->check(number_in(8, 16))
      ->check(CLI::IsMember({8, 12, 16}))
      ->capture_default_str();
  cmd->add_option("--format", opts->format, "png, pgm, tiff or raw")
      ->check(CLI::IsMember({"png", "pgm", "tiff", "raw"}))
      ->capture_default_str();
  cmd->add_option("--read-noise", opts->read_noise, "Read noise, 1-sigma grey levels on the 8-bit scale")
      ->check(number_in(0.0, 255.0));
  cmd->add_option("--conditions", opts->conditions,
                  "clean, or field: speckle, lamps, reflections, dark and white stretches, blur, defects "
                  "(docs/simulation.md)")
      ->check(CLI::IsMember({"clean", "field"}))
      ->capture_default_str();
  cmd->add_flag("--overwrite", opts->overwrite, "Replace a dataset already in the output folder");
  cmd->add_flag("--json", opts->json, "Print one JSON object on stdout");
  cmd->callback([&action, opts] { action = [opts] { return run_simulate(*opts); }; });
}

}  // namespace omniprof::cli
