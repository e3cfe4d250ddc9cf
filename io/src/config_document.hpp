#pragma once
// Reading the project's settings files (sensor file, capture config): JSON, or the same
// keys in YAML. Internal to the SDK.
#include <nlohmann/json.hpp>
#include <string>

namespace omniprof {

/// Parses `text` (read from `source`, a path used for messages and the .yaml/.yml
/// extension) into a JSON object; FormatError naming `what` and the source otherwise.
nlohmann::json parse_config_document(const std::string& text, const std::string& source, const std::string& what);

}  // namespace omniprof
