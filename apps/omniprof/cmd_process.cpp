// SPDX-License-Identifier: BSD-3-Clause
// `omniprof process`: a dataset's frames to a world-frame point cloud.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "interruptible.hpp"
#include "number_option.hpp"
#include "omniprof/calibration/refined_process.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/process.hpp"
#include "progress_line.hpp"

namespace omniprof::cli {
namespace {

struct ProcessArgs {
  std::string dataset;
  std::vector<std::string> outputs;
  std::string sensor;
  std::string color = "none";
  bool organized = false;
  std::string crs;
  double max_range_sigma = 0;
  std::string selection = "strongest";
  int threads = 0;
  bool json = false;
  bool refine = false;
  bool straight_walls = false;
  std::string trajectory;
};

// trajectory.csv beside the first output unless --trajectory says where.
std::string trajectory_path(const ProcessArgs& args) {
  if (!args.trajectory.empty()) return args.trajectory;
  return (std::filesystem::path(args.outputs.front()).parent_path() / "trajectory.csv").string();
}

int run(const ProcessArgs& args, bool sigma_given) {
  ProcessOptions options;
  options.dataset = args.dataset;
  options.outputs.assign(args.outputs.begin(), args.outputs.end());
  if (!args.sensor.empty()) options.sensor = args.sensor;
  if (sigma_given) options.reconstruction.max_range_sigma = args.max_range_sigma;
  options.extraction.selection = parse_peak_selection(args.selection);
  options.threads = args.threads;
  options.cloud.color = parse_cloud_color(args.color);
  options.cloud.organized = args.organized;
  options.cloud.crs = args.crs;
  if (::isatty(STDERR_FILENO) != 0) {
    options.progress = [line = ProgressLine()](const ProcessProgress& p) mutable {
      line.update(p.frames_done, p.frames_total, [&] {
        const double fps = p.seconds > 0 ? static_cast<double>(p.frames_done) / p.seconds : 0.0;
        return fmt::format("frames {}/{}  {:.1f} frames/s  points {}  skipped {}", p.frames_done,
                           p.frames_total, fps, p.points, p.skipped_frames);
      });
    };
  }
  // SIGINT/SIGTERM/SIGHUP end the run at the next frame; no output is left, not even
  // its temporary files (docs/reliability.md).
  std::optional<RefinedProcessResult> refined;
  ProcessSummary s;
  const auto interrupted = run_interruptible([&](const std::atomic<bool>& stop) {
    options.stop = &stop;
    if (args.refine) {
      RefinedProcessOptions r;
      r.refiner.threads = std::max(1, args.threads);
      r.refiner.straight_walls = args.straight_walls;
      r.trajectory = trajectory_path(args);
      r.refining = [](std::size_t frames) {
        fmt::print(stderr, "refining the trajectory of {} frames\n", frames);
      };
      refined = process_refined(options, r);
      s = refined->summary;
    } else {
      s = process_dataset(options);
    }
  });
  if (interrupted) return *interrupted;
  if (args.json) {
    nlohmann::json doc{{"frames", s.frames},
                       {"points", s.points},
                       {"skipped_frames", s.skipped_frames},
                       {"processed_frames", s.processed_frames},
                       {"incomplete_frames", s.incomplete_frames},
                       {"filtered_points", s.filtered_points},
                       {"invalid_points", s.invalid_points},
                       {"rays_in_fan", s.rays_in_fan},
                       {"rays_with_peak", s.rays_with_peak},
                       {"min_frame_coverage", s.min_frame_coverage},
                       {"ignored_tail", s.ignored_tail},
                       {"threads", s.threads},
                       {"seconds", s.seconds},
                       {"fps", s.fps},
                       {"outputs", args.outputs}};
    if (refined) {
      doc["refinement"] = nlohmann::json::parse(refiner_report_json(refined->report));
      doc["refinement"]["trajectory"] = trajectory_path(args);
    }
    print_json(doc);
  } else {
    fmt::print("{} frames ({} processed, {} outside the odometry span) -> {} points\n", s.frames,
               s.processed_frames, s.skipped_frames, s.points);
    if (s.filtered_points > 0) fmt::print("{} points above --max-range-sigma dropped\n", s.filtered_points);
    fmt::print("{:.2f} s, {:.1f} frames/s on {} threads\n", s.seconds, s.fps, s.threads);
    for (const auto& output : args.outputs) fmt::print("wrote {}\n", output);
    if (refined) {
      const auto& r = refined->report;
      fmt::print(
          "refined {} windows ({} with directions left to odometry), residual RMS {:.3f} -> {:.3f} mm, "
          "{:.2f} s\n",
          r.windows.size(), r.degenerate_windows, r.rms_before * 1e3, r.rms_after * 1e3, r.seconds);
      if (const auto& b = r.heading_bias) {
        fmt::print("heading bias {:+.4f} +- {:.4f} deg/m from {} walls: {}\n", b->deg_per_m,
                   b->sigma_deg_per_m, b->walls,
                   b->applied ? "removed" : "not removed (not told apart from none)");
      }
      fmt::print("wrote {}\n", trajectory_path(args));
    }
  }
  return 0;
}

}  // namespace

void register_process(CLI::App& app, Action& action) {
  auto args = std::make_shared<ProcessArgs>();
  auto* cmd = app.add_subcommand(
      "process", "Frames of a dataset to a world-frame point cloud (.obj, .ply, .pcd, .las, .mcap)");
  cmd->add_option("DATASET", args->dataset, "Dataset folder (docs/formats.md)")->required();
  cmd->add_option("--output,-o", args->outputs,
                  "Point-cloud file; the extension picks the format (repeat for several)")
      ->required()
      ->take_all()
      ->allow_extra_args(false);  // one file per --output, so a DATASET after it stays DATASET
  cmd->add_option("--sensor", args->sensor, "Sensor file to use instead of DATASET/sensor.json");
  cmd->add_option("--color", args->color,
                  "PLY colour: none, height, intensity or range_sigma (viridis over the cloud's range)")
      ->check(CLI::IsMember({"none", "height", "intensity", "range_sigma"}))
      ->capture_default_str();
  cmd->add_flag("--organized", args->organized,
                "PCD: organised, width = rays, height = frames (NaN where no peak)");
  cmd->add_option("--crs", args->crs,
                  "LAS: the world frame's coordinate reference system (EPSG:25832), as WKT");
  auto* sigma = cmd->add_option("--max-range-sigma", args->max_range_sigma,
                                "Drop points whose predicted 1-sigma range error exceeds this, metres")
                    ->check(above(0.0));
  cmd->add_option("--selection", args->selection,
                  "Peak a ray reports: strongest, nearest, farthest or continuity (docs/extraction.md)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads,
                  fmt::format("Worker threads, at most {} (0: one per core)", kMaxProcessThreads))
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Print one JSON object on stdout");
  auto* refine = cmd->add_flag(
      "--refine", args->refine,
      "Correct the odometry by registering the profiles (docs/reconstruction.md); writes trajectory.csv");
  cmd->add_option(
         "--trajectory", args->trajectory,
         "Where --refine writes the refined trajectory (default: trajectory.csv beside the first output)")
      ->needs(refine);
  cmd->add_flag("--straight-walls", args->straight_walls,
                "With --refine: the walls are straight along each straight stretch of the drive, so the "
                "odometry's heading drift is estimated from them and removed first")
      ->needs(refine);
  cmd->callback(
      [&action, args, sigma] { action = [args, sigma] { return run(*args, sigma->count() > 0); }; });
}

}  // namespace omniprof::cli
