// SPDX-License-Identifier: BSD-3-Clause
#include "image_input.hpp"

#include "omniprof/io/image_file.hpp"
#include "omniprof/io/sensor_file.hpp"

namespace omniprof::cli {

ImageInput load_image_input(const std::filesystem::path& image, const std::string& sensor_file) {
  ImageInput in;
  int depth16 = 16;
  if (!sensor_file.empty()) {
    in.sensor = load_sensor_config(sensor_file);
    if (in.sensor.camera.bit_depth > 8) depth16 = in.sensor.camera.bit_depth;
  }
  in.frame = read_image(image, depth16);
  if (sensor_file.empty()) in.sensor = default_sensor_config(in.frame.view().width, in.frame.view().height);
  return in;
}

}  // namespace omniprof::cli
