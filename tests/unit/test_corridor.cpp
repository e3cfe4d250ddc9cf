// SPDX-License-Identifier: BSD-3-Clause
// The main job's acceptance through the C++ API: a virtual corridor drive at
// default noise, processed with odometry and the mount, against ground truth.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/dataset_writer.hpp"
#include "omniprof/io/process.hpp"
#include "omniprof/sim/cloud_error.hpp"
#include "omniprof/sim/simulation_config.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

namespace fs = std::filesystem;
using namespace omniprof;

namespace {

TEST(Corridor, WorldErrorAndCoverageMeetTheAcceptance) {
  const fs::path dir = fs::temp_directory_path() / ("omniprof-corridor-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SimulationConfig config = default_simulation_config("corridor");
  config.frames = 12;  // a short stretch of the drive: the full 400 frames run in the main job
  VirtualSensor sim(config);
  {
    DatasetWriter writer(dir / "data", sim.sensor(), {.format = ImageFormat::Raw});
    writer.write_odometry(sim.odometry());
    std::vector<std::uint8_t> pixels(sim.frame_bytes());
    const auto stride = static_cast<std::ptrdiff_t>(sim.frame_bytes() / sim.sensor().camera.height);
    for (std::size_t k = 0; k < sim.frame_count(); ++k) {
      writer.write_frame(sim.render(k, pixels.data(), stride), sim.frame_info(k));
    }
  }
  const SceneTruth truth = SceneTruth::parse(sim.truth_json(), "truth.json");

  ProcessOptions options;
  options.dataset = dir / "data";
  options.outputs = {dir / "corridor.ply"};
  const ProcessSummary summary = process_dataset(options);
  EXPECT_EQ(summary.frames, 12u);
  EXPECT_EQ(summary.skipped_frames, 0u);

  const auto cloud = read_ply(dir / "corridor.ply");
  const CloudError e = evaluate_cloud(cloud, truth);
  fs::remove_all(dir);
  EXPECT_EQ(e.points, summary.points);
  EXPECT_LE(e.rms, 0.2e-3);
  EXPECT_LE(e.p99, 1e-3);
  EXPECT_EQ(e.frames, 12u);
  EXPECT_GE(e.min_coverage, 0.99);
  EXPECT_EQ(e.frames_below_99, 0u);

  // The evaluation itself must notice a cloud that is off: 5 mm across the corridor and up.
  auto shifted = cloud;
  for (auto& p : shifted) {
    p.y += 0.005F;
    p.z += 0.005F;
  }
  EXPECT_GT(evaluate_cloud(shifted, truth).rms, 3e-3);
  // and one that misses every other frame.
  std::vector<CloudPoint> half;
  for (const auto& p : cloud) {
    if (p.frame % 2 == 0) half.push_back(p);
  }
  EXPECT_EQ(evaluate_cloud(half, truth).frames_below_99, 6u);
}

}  // namespace
