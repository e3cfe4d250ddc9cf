// SPDX-License-Identifier: BSD-3-Clause
// `omniprof process-many`: datasets on a Dask cluster. Parsing happens here, so usage
// errors look like every other subcommand's; the work is omniprof.distributed's, run by
// the interpreter the Python module was built for (docs/distributed.md).
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "number_option.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof::cli {
namespace {

namespace fs = std::filesystem;

struct ProcessManyArgs {
  std::vector<std::string> datasets;
  std::string output_dir;
  std::string format = "ply";
  std::string scheduler;
  int workers = 0;
  std::string sensor;
  int frames_per_task = 64;
  double max_range_sigma = 0;
  bool refine = false;
  bool straight_walls = false;
  bool json = false;
};

#ifdef OMNIPROF_PYTHON_EXECUTABLE
// The installed package (PREFIX/bin/omniprof -> PREFIX/<python dir>) wins over the build tree's.
fs::path python_package_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path installed = fs::path(OMNIPROF_PYTHON_INSTALL_DIR).is_absolute()
                                 ? fs::path(OMNIPROF_PYTHON_INSTALL_DIR)
                                 : exe.parent_path().parent_path() / OMNIPROF_PYTHON_INSTALL_DIR;
  if (!ec && fs::exists(installed / "omniprof" / "distributed.py")) return installed;
  return OMNIPROF_PYTHON_BUILD_DIR;
}

std::vector<std::string> python_argv(const ProcessManyArgs& a, bool sigma_given) {
  std::vector<std::string> argv{OMNIPROF_PYTHON_EXECUTABLE, "-m", "omniprof.distributed"};
  argv.insert(argv.end(), a.datasets.begin(), a.datasets.end());
  argv.insert(argv.end(), {"--output-dir", a.output_dir, "--format", a.format, "--frames-per-task",
                           std::to_string(a.frames_per_task)});
  if (!a.scheduler.empty()) argv.insert(argv.end(), {"--scheduler", a.scheduler});
  if (a.workers > 0) argv.insert(argv.end(), {"--workers", std::to_string(a.workers)});
  if (!a.sensor.empty()) argv.insert(argv.end(), {"--sensor", a.sensor});
  if (sigma_given) argv.insert(argv.end(), {"--max-range-sigma", fmt::format("{:.17g}", a.max_range_sigma)});
  if (a.refine) argv.emplace_back("--refine");
  if (a.straight_walls) argv.emplace_back("--straight-walls");
  if (a.json) argv.emplace_back("--json");
  return argv;
}

int run(const ProcessManyArgs& args, bool sigma_given) {
  const fs::path package = python_package_dir();
  if (!fs::exists(package / "omniprof" / "distributed.py")) {
    throw IoError("the omniprof Python package is neither installed nor in the build tree (" +
                  package.string() + ")");
  }
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = package.string() + (old != nullptr && *old != '\0' ? ":" + std::string(old) : "");
  ::setenv("PYTHONPATH", path.c_str(), 1);
  const std::vector<std::string> argv = python_argv(args, sigma_given);
  std::vector<char*> c_argv;
  for (const auto& a : argv) c_argv.push_back(const_cast<char*>(a.c_str()));
  c_argv.push_back(nullptr);
  std::cout.flush();
  ::execv(c_argv[0], c_argv.data());
  throw IoError(fmt::format("cannot run {}: {}", argv[0], std::strerror(errno)));
}
#else
int run(const ProcessManyArgs&, bool) {
  throw ConfigError("process-many",
                    "this omniprof was built without the Python module (OMNIPROF_BUILD_PYTHON=OFF)");
}
#endif

}  // namespace

void register_process_many(CLI::App& app, Action& action) {
  auto args = std::make_shared<ProcessManyArgs>();
  auto* cmd = app.add_subcommand(
      "process-many", "Datasets to point clouds on a Dask cluster: DIR/NAME.EXT each, identical to process");
  cmd->add_option("DATASET", args->datasets, "Dataset folders (docs/formats.md)")->required();
  cmd->add_option("--output-dir", args->output_dir, "Folder for the clouds, NAME.EXT per dataset")
      ->required();
  cmd->add_option("--format", args->format, "Cloud format by extension: ply, obj, pcd, ...")
      ->capture_default_str();
  cmd->add_option("--scheduler", args->scheduler,
                  "Dask scheduler address (tcp://HOST:PORT) or scheduler file");
  cmd->add_option("--workers", args->workers, "Local cluster of N worker processes (default: one per core)")
      ->check(number_in(1, 1024))
      ->excludes("--scheduler");
  cmd->add_option("--sensor", args->sensor, "Sensor file for every dataset instead of its sensor.json");
  cmd->add_option("--frames-per-task", args->frames_per_task, "Frames in one Dask task")
      ->check(at_least(1))
      ->capture_default_str();
  auto* sigma = cmd->add_option("--max-range-sigma", args->max_range_sigma,
                                "Drop points whose predicted 1-sigma range error exceeds this, metres")
                    ->check(above(0.0));
  auto* refine =
      cmd->add_flag("--refine", args->refine,
                    "Correct each dataset's odometry first, as process --refine (a task per dataset; "
                    "DIR/NAME.trajectory.csv beside its cloud)");
  cmd->add_flag(
         "--straight-walls", args->straight_walls,
         "With --refine: remove the odometry's heading drift first, as process --refine --straight-walls")
      ->needs(refine);
  cmd->add_flag("--json", args->json, "Print one JSON object on stdout");
  cmd->callback(
      [&action, args, sigma] { action = [args, sigma] { return run(*args, sigma->count() > 0); }; });
}

}  // namespace omniprof::cli
