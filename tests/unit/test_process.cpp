// SPDX-License-Identifier: BSD-3-Clause
// The processing pipeline through the C++ API: ring datasets whose true laser
// radius is known on every ray, with odometry that covers only some frames.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/cloud_writer.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/io/process.hpp"
#include "ring_dataset.hpp"

namespace fs = std::filesystem;
using namespace omniprof;
using ::testing::HasSubstr;

namespace {

class Process : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omniprof-process-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dataset(const std::string& name, const test::RingDatasetSpec& spec) {
    test::write_ring_dataset(dir_ / name, spec);
    return dir_ / name;
  }
  ProcessSummary run(const fs::path& data, const std::string& output, int threads = 2) {
    ProcessOptions options;
    options.dataset = data;
    options.outputs = {dir_ / "out" / output};
    options.threads = threads;
    return process_dataset(options);
  }
  std::size_t files_in_out() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir_ / "out"), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(Process, WorldPointsMatchTheTruthAndFramesOutsideOdometryAreSkipped) {
  const test::RingDatasetSpec spec{.frames = 8, .odometry_first = 2, .odometry_last = 6};
  const auto data = dataset("rings", spec);
  const ProcessSummary s = run(data, "cloud.ply");
  EXPECT_EQ(s.frames, 8u);
  EXPECT_EQ(s.skipped_frames, 3u);
  EXPECT_EQ(s.processed_frames, 5u);
  EXPECT_EQ(s.points, s.rays_with_peak);
  EXPECT_GE(s.rays_with_peak, s.rays_in_fan * 99 / 100);

  const auto cloud = read_ply(dir_ / "out" / "cloud.ply");
  ASSERT_EQ(cloud.size(), s.points);
  const SensorConfig sensor = test::ring_sensor(spec);
  const SensorModel model(sensor);
  const auto odometry = read_odometry_csv(data / "odometry.csv");
  double worst = 0;
  for (const CloudPoint& p : cloud) {
    ASSERT_GE(p.frame, 2u);
    ASSERT_LE(p.frame, 6u);
    const double phi = model.ray_angle(p.ray);
    const double r_true = test::ring_radius(static_cast<int>(p.frame), phi);
    const double rho = model.range_from_pixel_radius(r_true);
    const Eigen::Vector3d sensor_point(rho * std::cos(phi), rho * std::sin(phi), -sensor.baseline);
    const auto world_base = pose_at(odometry, test::ring_timestamp(static_cast<int>(p.frame)));
    ASSERT_TRUE(world_base.has_value());
    const Eigen::Vector3d truth = *world_base * sensor.mount * sensor_point;
    // Allowed: 0.1 px of extraction error on the radius, turned into range.
    const double allowed = model.range_sigma(r_true, 0.1) + 1e-5;
    const double error = (Eigen::Vector3d(p.x, p.y, p.z) - truth).norm();
    worst = std::max(worst, error / allowed);
    ASSERT_GT(p.range_sigma, 0.0f);
    ASSERT_LT(p.range_sigma, allowed);  // a clean line: well under a tenth of a pixel
  }
  EXPECT_LT(worst, 1.0);
}

TEST_F(Process, OutputDoesNotDependOnTheThreadCount) {
  const auto data = dataset("rings", {.frames = 7});
  run(data, "one.ply", 1);
  run(data, "three.ply", 3);
  EXPECT_EQ(read_text_file(dir_ / "out" / "one.ply"), read_text_file(dir_ / "out" / "three.ply"));
}

TEST_F(Process, RawContainerAndImagesGiveTheSameCloud) {
  run(dataset("png", {.frames = 4, .bit_depth = 12}), "png.ply");
  run(dataset("raw", {.frames = 4, .bit_depth = 12, .format = ImageFormat::Raw}), "raw.ply");
  EXPECT_EQ(read_text_file(dir_ / "out" / "png.ply"), read_text_file(dir_ / "out" / "raw.ply"));
}

// What omniprof.distributed relies on: ranges in order, with the sensor and odometry
// handed over already loaded, write exactly the whole run's bytes.
TEST_F(Process, FrameRangesInOrderWriteTheWholeRunsCloud) {
  const test::RingDatasetSpec spec{
      .frames = 9, .format = ImageFormat::Raw, .odometry_first = 1, .odometry_last = 7};
  const auto data = dataset("rings", spec);
  run(data, "whole.ply");
  DatasetReaderOptions given;
  given.sensor_config = test::ring_sensor(spec);
  given.odometry = read_odometry_csv(data / "odometry.csv");
  const DatasetReader reader(data, given);
  auto writer = open_cloud_writer(dir_ / "out" / "pieces.ply");
  CloudWriter* const sinks[] = {writer.get()};
  std::uint64_t frames = 0;
  for (const FrameRange& range : split_frames(reader.size(), 4)) {
    ProcessOptions options;
    options.threads = 2;
    options.frames = range;
    frames += process_frames(reader, options, sinks).frames;
  }
  writer->commit();
  EXPECT_EQ(frames, 9u);
  EXPECT_EQ(read_text_file(dir_ / "out" / "whole.ply"), read_text_file(dir_ / "out" / "pieces.ply"));
}

TEST_F(Process, SplitFramesCoversEveryFrameOnce) {
  EXPECT_EQ(split_frames(10, 4), (std::vector<FrameRange>{{0, 4}, {4, 8}, {8, 10}}));
  EXPECT_EQ(split_frames(4, 4), (std::vector<FrameRange>{{0, 4}}));
  EXPECT_TRUE(split_frames(0, 4).empty());
  EXPECT_THROW(split_frames(4, 0), ConfigError);
}

TEST_F(Process, ARangeOutsideTheDatasetIsAConfigError) {
  const auto data = dataset("rings", {.frames = 3});
  const DatasetReader reader(data);
  ProcessOptions options;
  options.frames = FrameRange{2, 4};
  try {
    process_frames(reader, options, {});
    FAIL() << "processed frames past the end";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "frames");
  }
}

TEST_F(Process, ACorruptFrameStopsTheRunAndLeavesNoFile) {
  const auto data = dataset("rings", {.frames = 8});
  std::ofstream(data / "frames" / "00000005.png", std::ios::binary) << "not a png at all";
  try {
    run(data, "cloud.obj");
    FAIL() << "processed a corrupt frame";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("00000005.png"));
  }
  EXPECT_EQ(files_in_out(), 0u);
}

TEST_F(Process, BadOutputsFailBeforeAnyWork) {
  const auto data = dataset("rings", {.frames = 2});
  EXPECT_THROW(run(data, "cloud.xyz"), ConfigError);
  EXPECT_THROW(run(data, "missing/cloud.ply"), IoError);
  EXPECT_EQ(files_in_out(), 0u);
}

}  // namespace
