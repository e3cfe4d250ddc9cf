// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The sensor file's keys read from a config document, for the sensor file itself and for
// the files that hold one (the scene file's "sensor", truth.json). Internal.
#include "config_reader.hpp"
#include "omniprof/core/sensor_config.hpp"

namespace omniprof {

/// Reads and validates the sensor keys of `root` under the policy of docs/formats.md:
/// every key inside OmniProf's sections must be known; an unknown top-level key is an
/// error when it is a near miss of a section name, otherwise it is left to other tools.
SensorConfig read_sensor_config(const ConfigNode& root);

/// The top-level half of that policy alone (the capture config file applies it too).
void check_sensor_sections(const ConfigNode& root);

}  // namespace omniprof
