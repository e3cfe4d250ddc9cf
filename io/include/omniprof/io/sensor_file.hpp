// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The sensor file (docs/formats.md): JSON or YAML to SensorConfig and back.
#include <filesystem>
#include <string>

#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

/// Parses JSON or YAML text (`source` names it in error messages).
SensorConfig parse_sensor_config(const std::string& text, const std::string& source);

/// Loads `sensor.json` or `sensor.yaml` (by extension; anything else is tried as JSON).
SensorConfig load_sensor_config(const std::filesystem::path& path);

/// Serialises to the layout of docs/formats.md (focal_length form).
std::string to_json(const SensorConfig& config);

/// Writes atomically (temporary file and rename).
void save_sensor_config(const SensorConfig& config, const std::filesystem::path& path);

}  // namespace omniprof
