// SPDX-License-Identifier: BSD-3-Clause
#include "config_document.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

// YAML 1.2 core-schema spellings of the non-finite numbers; they read as numbers so that
// the reader's finiteness check names the key.
bool non_finite_scalar(const std::string& text, double& out) {
  if (text == ".nan" || text == ".NaN" || text == ".NAN") {
    out = std::numeric_limits<double>::quiet_NaN();
  } else if (text == ".inf" || text == ".Inf" || text == ".INF" || text == "+.inf") {
    out = std::numeric_limits<double>::infinity();
  } else if (text == "-.inf" || text == "-.Inf" || text == "-.INF") {
    out = -std::numeric_limits<double>::infinity();
  } else {
    return false;
  }
  return true;
}

// An unquoted scalar: bool, integer (an integer too large for 64 bits stays a number,
// so the reader reports it out of range rather than wrapped), number, else text.
json plain_scalar(const std::string& text) {
  if (text == "true" || text == "false") return text == "true";
  const char* begin = text.data();
  const char* end = begin + text.size();
  long long integer = 0;
  if (const auto [ptr, ec] = std::from_chars(begin, end, integer); ec == std::errc() && ptr == end)
    return integer;
  double number = 0;
  if (non_finite_scalar(text, number)) return number;
  if (!text.empty() && text.find_first_of(" \t") == std::string::npos) {
    char* stop = nullptr;
    errno = 0;
    number = std::strtod(begin, &stop);
    if (stop == end) return number;  // ERANGE gives +-HUGE_VAL: not finite, named by the reader
  }
  return text;
}

// Converts a YAML node, counting every value produced: aliases share one node in
// yaml-cpp, but the JSON copy expands them, so the count is what bounds the expansion.
class YamlConverter {
 public:
  YamlConverter(const ConfigLimits& limits) : limits_(limits) {}

  json convert(const YAML::Node& node, std::size_t depth) {
    if (++values_ > limits_.max_yaml_values) {
      throw FormatError("more than " + std::to_string(limits_.max_yaml_values) +
                        " values after expanding aliases (an alias bomb?)");
    }
    if (depth > limits_.max_depth)
      throw FormatError("nested deeper than " + std::to_string(limits_.max_depth));
    switch (node.Type()) {
      case YAML::NodeType::Map: {
        json out = json::object();
        for (const auto& item : node) out[item.first.as<std::string>()] = convert(item.second, depth + 1);
        return out;
      }
      case YAML::NodeType::Sequence: {
        json out = json::array();
        for (const auto& item : node) out.push_back(convert(item, depth + 1));
        return out;
      }
      case YAML::NodeType::Scalar:
        return node.Tag() == "!" ? json(node.Scalar()) : plain_scalar(node.Scalar());  // "!": quoted
      default:
        return nullptr;
    }
  }

 private:
  const ConfigLimits& limits_;
  std::size_t values_ = 0;
};

json parse_json(const std::string& text, const ConfigLimits& limits) {
  const json::parser_callback_t guard = [&](int depth, json::parse_event_t, json&) {
    if (static_cast<std::size_t>(depth) > limits.max_depth) {
      throw FormatError("nested deeper than " + std::to_string(limits.max_depth));
    }
    return true;
  };
  return json::parse(text, guard);
}

bool looks_like_yaml(const std::string& text, const std::string& source) {
  const auto ends_with = [&](const char* ext) {
    const std::string e(ext);
    return source.size() >= e.size() && source.compare(source.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".yaml") || ends_with(".yml")) return true;
  const auto first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos && text[first] != '{';
}

std::string read_bounded(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open " + path.string() + ": " + std::strerror(errno));
  std::string text;
  std::array<char, 65536> chunk{};
  while (in.read(chunk.data(), chunk.size()) || in.gcount() > 0) {
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      throw FormatError(path.string() + ": larger than " + std::to_string(max_bytes >> 20) +
                        " MiB, not a settings file");
    }
  }
  if (in.bad()) throw IoError("cannot read " + path.string());
  return text;
}

}  // namespace

json parse_config_document(const std::string& text, const std::string& source, const std::string& what,
                           const ConfigLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw FormatError(source + ": larger than " + std::to_string(limits.max_bytes >> 20) + " MiB, not a " +
                      what);
  }
  json doc;
  try {
    doc = looks_like_yaml(text, source) ? YamlConverter(limits).convert(YAML::Load(text), 0)
                                        : parse_json(text, limits);
  } catch (const std::exception& e) {
    throw FormatError(source + ": not a valid " + what + ": " + e.what());
  }
  if (!doc.is_object()) throw FormatError(source + ": a " + what + " must be a JSON/YAML object");
  return doc;
}

json load_config_document(const std::filesystem::path& path, const std::string& what,
                          const ConfigLimits& limits) {
  return parse_config_document(read_bounded(path, limits.max_bytes), path.string(), what, limits);
}

}  // namespace omniprof
