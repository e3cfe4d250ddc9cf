// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Exposure control settings from the capture config file's "exposure" object and from
// command-line text (docs/capture.md, "Exposure control").
#include <filesystem>
#include <string>

#include "omniprof/core/exposure_controller.hpp"

namespace omniprof {

/// The "exposure" object of a capture config (JSON or YAML) over `base`; `base` unchanged
/// when the file has none. Unknown keys and bad values are ConfigErrors naming the key
/// (`exposure.target`...); IoError / FormatError for an unreadable or malformed file.
ExposureControlConfig load_exposure_config(const std::filesystem::path& config,
                                           ExposureControlConfig base = {});

/// "MIN:MAX" in microseconds into config.min_us / max_us; ConfigError naming `key` otherwise.
void parse_exposure_range(const std::string& text, ExposureControlConfig& config,
                          const std::string& key = "--exposure-range");

}  // namespace omniprof
