// SPDX-License-Identifier: BSD-3-Clause
// `omniprof evaluate`: a point cloud against the truth of a simulated dataset.
#include <fmt/format.h>

#include <filesystem>

#include "commands.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/sim/cloud_error.hpp"

namespace omniprof::cli {
namespace {

struct EvaluateArgs {
  std::string cloud;
  std::string truth;
  bool json = false;
};

int run(const EvaluateArgs& args) {
  std::filesystem::path truth_path = args.truth;
  if (std::filesystem::is_directory(truth_path)) truth_path /= "truth.json";
  const SceneTruth truth = SceneTruth::load(truth_path);
  CloudFieldSet fields;
  const auto points = read_cloud(args.cloud, &fields);
  const CloudError e = evaluate_cloud(points, truth);
  // Coverage is counted per frame: a cloud without a frame field would put every point in
  // frame 0 and report the others as empty.
  const auto coverage = [&](auto value) { return fields.frame ? nlohmann::json(value) : nlohmann::json(); };
  if (args.json) {
    print_json({{"points", e.points},
                {"rms", e.rms},
                {"mean", e.mean},
                {"median", e.median},
                {"p95", e.p95},
                {"p99", e.p99},
                {"max", e.max},
                {"frames", coverage(e.frames)},
                {"min_coverage", coverage(e.min_coverage)},
                {"mean_coverage", coverage(e.mean_coverage)},
                {"frames_below_99", coverage(e.frames_below_99)}});
  } else {
    fmt::print("{} points against {} ({} scene)\n", e.points, truth_path.string(), truth.scene_type());
    fmt::print("point-to-surface error: RMS {:.4f} mm, median {:.4f} mm, p99 {:.4f} mm, max {:.4f} mm\n",
               e.rms * 1e3, e.median * 1e3, e.p99 * 1e3, e.max * 1e3);
    if (fields.frame) {
      fmt::print("visible rays with a point: {:.2f}% on average, {:.2f}% in the worst of {} frames\n",
                 e.mean_coverage * 100, e.min_coverage * 100, e.frames);
    } else {
      fmt::print("coverage per frame: not known, {} holds no frame field (give a .ply or .pcd)\n",
                 args.cloud);
    }
  }
  return 0;
}

}  // namespace

void register_evaluate(CLI::App& app, Action& action) {
  auto args = std::make_shared<EvaluateArgs>();
  auto* cmd =
      app.add_subcommand("evaluate", "A point cloud's error against a simulated dataset's truth.json");
  cmd->add_option("CLOUD", args->cloud, "Point cloud (.ply keeps the frame of each point; .obj, .pcd)")
      ->required();
  cmd->add_option("--truth", args->truth, "truth.json, or the simulated dataset holding it")->required();
  cmd->add_flag("--json", args->json, "Print one JSON object on stdout");
  cmd->callback([&action, args] { action = [args] { return run(*args); }; });
}

}  // namespace omniprof::cli
