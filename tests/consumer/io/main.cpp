// SPDX-License-Identifier: BSD-3-Clause
// The io component: a sensor file written and read back, a cloud written and read back.
#include <cstdio>
#include <filesystem>
#include <omniprof/io/cloud_reader.hpp>
#include <omniprof/io/cloud_writer.hpp>
#include <omniprof/io/sensor_file.hpp>
#include <vector>

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : ".";
  omniprof::save_sensor_config(omniprof::default_sensor_config(), dir / "sensor.json");
  const omniprof::SensorConfig back = omniprof::load_sensor_config(dir / "sensor.json");
  std::vector<omniprof::CloudPoint> points(3);
  points[1].x = 1.5f;
  const auto writer = omniprof::open_cloud_writer(dir / "cloud.ply");
  writer->write(points);
  writer->commit();
  const auto read = omniprof::read_cloud(dir / "cloud.ply");
  std::printf("sensor %d x %d, %zu points\n", back.camera.width, back.camera.height, read.size());
  return read.size() == 3 && read[1].x == 1.5f ? 0 : 1;
}
