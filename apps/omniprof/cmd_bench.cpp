// SPDX-License-Identifier: BSD-3-Clause
// `omniprof bench extract`: peak-extraction speed on one image held in memory, next to
// the OpenCV way and one plain read pass over the frame (docs/performance.md).
#include <fmt/format.h>
#include <time.h>

#include <chrono>
#include <opencv2/core.hpp>

#include "commands.hpp"
#include "extract_baselines.hpp"
#include "image_input.hpp"
#include "number_option.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/extract_batch.hpp"

namespace omniprof::cli {
namespace {

struct BenchExtractOptions {
  std::string image;
  std::string sensor;
  int iterations = 200;
  int threads = 1;
  std::string selection = "strongest";
  bool baselines = true;
  bool json = false;
};

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
  double wall = 0;  // seconds per call
  double cpu = 0;   // CPU seconds per call, all threads: what a loaded machine cannot inflate
};

// Per call of fn, over `n` calls after one warm-up call.
template <typename Fn>
Timing time_calls(int n, Fn&& fn) {
  fn();
  const double c0 = process_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) fn();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {wall / n, (process_cpu_seconds() - c0) / n};
}

}  // namespace

void register_bench(CLI::App& app, Action& action) {
  auto* bench = app.add_subcommand("bench", "Speed measurements");
  bench->require_subcommand(1);
  auto opts = std::make_shared<BenchExtractOptions>();
  auto* cmd = bench->add_subcommand("extract", "Times peak extraction on one image held in memory");
  cmd->add_option("IMAGE", opts->image, "8- or 16-bit grey image (PGM, PNG, TIFF)")->required();
  cmd->add_option("--sensor", opts->sensor, "Sensor file (default: the paper's design for the image's size)");
  cmd->add_option("--iterations", opts->iterations, "Frames to extract")
      ->check(number_in(1, 1000000))
      ->capture_default_str();
  cmd->add_option("--threads", opts->threads, "Threads of the batch (1: the calling thread only)")
      ->check(number_in(1, 256))
      ->capture_default_str();
  cmd->add_option("--selection", opts->selection,
                  "Peak a ray reports: strongest, nearest, farthest or continuity (as extract takes it)")
      ->capture_default_str();
  cmd->add_flag("!--no-baselines", opts->baselines, "Skip timing the OpenCV way and the read pass");
  cmd->add_flag("--json", opts->json, "Print one JSON object on stdout");
  cmd->callback([&action, opts] {
    action = [opts] {
      if (opts->iterations < 1) throw ConfigError("iterations", "must be at least 1");
      if (opts->threads < 1 || opts->threads > 256) throw ConfigError("threads", "must be between 1 and 256");
      ExtractorOptions eo;
      eo.selection = parse_peak_selection(opts->selection);
      const ImageInput in = load_image_input(opts->image, opts->sensor);
      const FrameView view = in.frame.view();
      const Extractor extractor(in.sensor, eo);
      Profile profile;
      Timing ours;
      if (opts->threads == 1) {
        ours = time_calls(opts->iterations, [&] { extractor.extract(view, {}, profile); });
      } else {
        // Every frame of the batch is the same image: throughput of one pool pass.
        ThreadPool pool(opts->threads);
        const std::vector<FrameView> views(static_cast<std::size_t>(opts->iterations), view);
        std::vector<Profile> out(views.size());
        ours = time_calls(1, [&] { extract_batch(extractor, views, {}, out, pool); });
        ours.wall /= opts->iterations;
        ours.cpu /= opts->iterations;
        profile = out.front();
      }
      nlohmann::json doc = {{"fps", 1.0 / ours.wall},
                            {"ms_per_frame", ours.wall * 1e3},
                            {"cpu_ms_per_frame", ours.cpu * 1e3},
                            {"peaks", profile.rays_with_peak},
                            {"rays_in_fan", profile.rays_in_fan},
                            {"threads", opts->threads},
                            {"iterations", opts->iterations},
                            {"width", view.width},
                            {"height", view.height}};
      if (opts->baselines) {
        cv::setNumThreads(1);  // the baseline is timed on one thread, like ours
        RemapExtractor remap(in.sensor);
        Profile remap_profile;
        const int n = std::max(1, opts->iterations / 4);
        const Timing cv_time = time_calls(n, [&] { remap.extract(view, remap_profile); });
        std::uint64_t sink = 0;
        const Timing floor_time = time_calls(opts->iterations, [&] { sink += read_pass(view); });
        // Ratios of CPU time per frame (all threads): robust on a shared machine, and
        // equal to the single-thread wall-time ratios on an idle one.
        const double ours_cpu = ours.cpu;
        doc["opencv_fps"] = 1.0 / cv_time.wall;
        doc["opencv_cpu_ms_per_frame"] = cv_time.cpu * 1e3;
        doc["memory_floor_fps"] = 1.0 / floor_time.wall;
        doc["memory_floor_cpu_ms_per_frame"] = floor_time.cpu * 1e3;
        doc["speedup_vs_opencv"] = cv_time.cpu / ours_cpu;
        doc["time_vs_memory_floor"] = ours_cpu / floor_time.cpu;
        doc["read_checksum"] = sink;  // keeps the read pass observable
      }
      if (opts->json) {
        print_json(doc);
      } else {
        fmt::print("{} x {}: {:.0f} fps ({:.3f} ms a frame, {:.3f} ms CPU, {} threads), {} peaks\n",
                   view.width, view.height, doc["fps"].get<double>(), doc["ms_per_frame"].get<double>(),
                   doc["cpu_ms_per_frame"].get<double>(), opts->threads, profile.rays_with_peak);
        if (opts->baselines) {
          fmt::print(
              "OpenCV way {:.0f} fps (CPU time {:.2f}x ours), one read pass {:.0f} fps (ours {:.2f}x its CPU "
              "time)\n",
              doc["opencv_fps"].get<double>(), doc["speedup_vs_opencv"].get<double>(),
              doc["memory_floor_fps"].get<double>(), doc["time_vs_memory_floor"].get<double>());
        }
      }
      return 0;
    };
  });
}

}  // namespace omniprof::cli
