// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The image-plus-sensor input shared by `extract` and `bench extract`.
#include <filesystem>
#include <string>

#include "omniprof/core/frame.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof::cli {

struct ImageInput {
  Frame frame;
  SensorConfig sensor;
};

/// Loads the image and the sensor file, or without one the paper's design for a camera
/// of the image's size (docs/cli.md). A 16-bit image takes the sensor file's
/// camera.bit_depth when it states one.
ImageInput load_image_input(const std::filesystem::path& image, const std::string& sensor_file);

}  // namespace omniprof::cli
