// SPDX-License-Identifier: BSD-3-Clause
// Trajectory refinement against extraction (docs/reconstruction.md): a 400-frame corridor
// drive with jittered odometry, processed on 2 threads with and without --refine. The issue
// asks that refining take less time than extracting: compare BM_ProcessRefined - BM_Process
// with BM_Process. And mount calibration on the L corridor's drive (its ray truth, every
// 8th ray), from a mount 2 degrees and 20 mm off, on 1 and 2 threads.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <numbers>
#include <vector>

#include "drive_profiles.hpp"
#include "omniprof/calibration/mount_calibrator.hpp"
#include "omniprof/calibration/refined_process.hpp"
#include "omniprof/io/dataset_writer.hpp"
#include "omniprof/io/process.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

using namespace omniprof;

namespace {

// The drive as a raw dataset under the temporary folder, written once and removed at exit.
struct Drive {
  Drive();
  ~Drive() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("omniprof-bench-refine-" + std::to_string(getpid()));
};

Drive::Drive() {
  SimulationConfig config = default_simulation_config("corridor");
  config.frames = 400;
  config.odometry_error.jitter_position = 0.005;
  config.odometry_error.jitter_rotation_deg = 0.3;
  config.odometry_error.scale = 0.01;
  VirtualSensor sensor(config);
  DatasetWriterOptions options;
  options.format = ImageFormat::Raw;
  options.overwrite = true;
  DatasetWriter writer(dir, sensor.sensor(), options);
  writer.write_odometry(sensor.odometry());
  std::vector<std::uint8_t> pixels(sensor.frame_bytes());
  const int stride = sensor.sensor().camera.width * (sensor.bit_depth() == 8 ? 1 : 2);
  for (std::size_t k = 0; k < sensor.frame_count(); ++k) {
    sensor.render(k, pixels.data(), stride);
    const FrameView view{pixels.data(), sensor.sensor().camera.width, sensor.sensor().camera.height,
                         stride,        sensor.pixel_format(),        sensor.bit_depth()};
    writer.write_frame(view, sensor.frame_info(k));
  }
  writer.close();
}

const std::filesystem::path& drive() {
  static const Drive d;
  return d.dir;
}

ProcessOptions process_options() {
  ProcessOptions o;
  o.dataset = drive();
  o.outputs = {drive() / "cloud.ply"};
  o.threads = 2;
  return o;
}

void BM_Process(benchmark::State& state) {
  const ProcessOptions o = process_options();
  for (auto _ : state) benchmark::DoNotOptimize(process_dataset(o));
  state.counters["frames"] = 400;
}

void BM_ProcessRefined(benchmark::State& state) {
  const ProcessOptions o = process_options();
  RefinedProcessOptions refined;
  refined.refiner.threads = 2;
  double seconds = 0;
  for (auto _ : state) {
    const RefinedProcessResult r = process_refined(o, refined);
    seconds += r.report.seconds;
    state.counters["rms_after_mm"] = r.report.rms_after * 1e3;
  }
  // The mean over the iterations, like the wall clock beside it.
  state.counters["refine_seconds"] = benchmark::Counter(seconds, benchmark::Counter::kAvgIterations);
}

void BM_MountCalibration(benchmark::State& state) {
  static const VirtualSensor sensor(default_simulation_config("lcorridor"));
  static const std::vector<ScanProfile> profiles = test::drive_profiles(sensor, 8, 0.0002);
  const Eigen::Isometry3d truth = sensor.sensor().mount;
  Eigen::Isometry3d start = truth;
  start.rotate(Eigen::AngleAxisd(2.0 * std::numbers::pi / 180, Eigen::Vector3d(1, 1, 1).normalized()));
  start.translation() += 0.020 * Eigen::Vector3d(1, -1, 1).normalized();
  MountCalibrationOptions options;
  options.threads = static_cast<int>(state.range(0));
  const MountCalibrator calibrator(options);
  for (auto _ : state) {
    const MountCalibration c = calibrator.calibrate(profiles, start);
    const Eigen::AngleAxisd rotation((truth.linear().transpose() * c.base_sensor.linear()).eval());
    state.counters["error_deg"] = rotation.angle() * 180 / std::numbers::pi;
    // The vertical lever arm is held (docs/reconstruction.md): the horizontal error.
    state.counters["error_xy_mm"] =
        (c.base_sensor.translation() - truth.translation()).head<2>().norm() * 1e3;
  }
  state.counters["profiles"] = static_cast<double>(profiles.size());
}

}  // namespace

BENCHMARK(BM_MountCalibration)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(2);
BENCHMARK(BM_Process)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK(BM_ProcessRefined)->Unit(benchmark::kSecond)->Iterations(3);
