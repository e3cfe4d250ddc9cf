// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Small datasets of synthetic ring frames with an exactly known laser radius on
// every ray, for the pipeline and CLI tests.
#include <filesystem>

#include "omniprof/core/image_format.hpp"
#include "omniprof/core/pose.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof::test {

struct RingDatasetSpec {
  int frames = 6;
  int width = 320;
  int height = 240;
  int bit_depth = 8;
  ImageFormat format = ImageFormat::Png;
  /// Odometry from the time of frame `odometry_first` to that of frame
  /// `odometry_last` (inclusive); no odometry.csv when odometry_last < 0.
  int odometry_first = 0;
  int odometry_last = -1;
};

/// The sensor of such a dataset: the paper's design scaled to the small camera, with a mount.
SensorConfig ring_sensor(const RingDatasetSpec& spec);
/// True laser radius (pixels) of frame k along phi.
double ring_radius(int frame, double phi);
/// Frame k's time stamp.
std::int64_t ring_timestamp(int frame);
/// T_world_base at time t: a turning, climbing drive.
PoseSample ring_pose(std::int64_t t_ns);

void write_ring_dataset(const std::filesystem::path& dir, const RingDatasetSpec& spec);

}  // namespace omniprof::test
