// SPDX-License-Identifier: BSD-3-Clause
#include "ring_dataset.hpp"

#include <cmath>
#include <vector>

#include "omniprof/io/dataset_writer.hpp"
#include "synthetic_frame.hpp"

namespace omniprof::test {

SensorConfig ring_sensor(const RingDatasetSpec& spec) {
  SensorConfig s = default_sensor_config(spec.width, spec.height);
  s.mount.translation() = Eigen::Vector3d(0.1, 0.0, 0.3);
  s.mount.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return s;
}

double ring_radius(int frame, double phi) { return 70.0 + 12.0 * std::sin(3.0 * phi) + 0.5 * frame; }

std::int64_t ring_timestamp(int frame) { return 1'000'000'000LL + 40'000'000LL * frame; }

PoseSample ring_pose(std::int64_t t_ns) {
  const double t = static_cast<double>(t_ns) * 1e-9;
  PoseSample p;
  p.timestamp_ns = t_ns;
  p.position = {0.5 * t, 0.1 * t * t, 0.02 * t};
  p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4 * t, Eigen::Vector3d::UnitZ()));
  return p;
}

void write_ring_dataset(const std::filesystem::path& dir, const RingDatasetSpec& spec) {
  const SensorConfig sensor = ring_sensor(spec);
  DatasetWriter writer(dir, sensor, {.format = spec.format, .overwrite = true});
  for (int k = 0; k < spec.frames; ++k) {
    SyntheticFrameSpec f;
    f.width = spec.width;
    f.height = spec.height;
    f.bit_depth = spec.bit_depth;
    f.scale = std::ldexp(1.0, spec.bit_depth - 8);
    f.cx = sensor.center.x();
    f.cy = sensor.center.y();
    f.noise_sigma = 1.0;
    f.seed = static_cast<std::uint32_t>(k + 1);
    f.lines.push_back({[k](double phi) { return ring_radius(k, phi); }, 1.5, 150.0});
    const Frame frame = render_synthetic(f);
    writer.write_frame(frame.view(), {.index = static_cast<std::uint64_t>(k),
                                      .device_timestamp_ns = ring_timestamp(k),
                                      .host_timestamp_ns = ring_timestamp(k) + 5000});
  }
  if (spec.odometry_last >= 0) {
    // Samples every 100 ms (coarser than the frames) spanning exactly the chosen frames.
    std::vector<PoseSample> samples;
    const std::int64_t t0 = ring_timestamp(spec.odometry_first);
    const std::int64_t t1 = ring_timestamp(spec.odometry_last);
    for (std::int64_t t = t0; t < t1; t += 100'000'000) samples.push_back(ring_pose(t));
    samples.push_back(ring_pose(t1));
    writer.write_odometry(samples);
  }
  writer.close();
}

}  // namespace omniprof::test
