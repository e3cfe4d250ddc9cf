// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reading the project's settings files (sensor, scene and capture config files): JSON,
// or the same keys in YAML, bounded so that a hostile file fails fast instead of growing
// without limit (a YAML alias bomb expands exponentially). Internal to the components.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace omniprof {

/// Bounds on one document, checked before (size) and while (depth, expansion) it is built.
struct ConfigLimits {
  std::size_t max_bytes = 64U << 20;       ///< text size; truth.json of a long simulation is a few MB
  std::size_t max_depth = 64;              ///< nesting of objects and arrays
  std::size_t max_yaml_values = 1U << 16;  ///< values after expanding YAML aliases (hand-written files)
};

/// Parses `text` (read from `source`, a path used for messages and the .yaml/.yml
/// extension) into a JSON object; FormatError naming `what` and the source otherwise.
nlohmann::json parse_config_document(const std::string& text, const std::string& source,
                                     const std::string& what, const ConfigLimits& limits = {});

/// Reads `path` (at most limits.max_bytes, never a directory) and parses it; IoError or
/// FormatError naming the file.
nlohmann::json load_config_document(const std::filesystem::path& path, const std::string& what,
                                    const ConfigLimits& limits = {});

}  // namespace omniprof
