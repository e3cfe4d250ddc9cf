#include "config_document.hpp"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

json yaml_to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      json out = json::object();
      for (const auto& item : node) out[item.first.as<std::string>()] = yaml_to_json(item.second);
      return out;
    }
    case YAML::NodeType::Sequence: {
      json out = json::array();
      for (const auto& item : node) out.push_back(yaml_to_json(item));
      return out;
    }
    case YAML::NodeType::Scalar: {
      const auto& text = node.Scalar();
      if (node.Tag() != "!") {  // unquoted: try number and bool
        if (text == "true" || text == "false") return text == "true";
        try {
          std::size_t used = 0;
          const double value = std::stod(text, &used);
          if (used == text.size()) {
            // An integer only where one fits: a larger one stays a number, and the key's
            // own check reports it out of range (casting it is undefined).
            if (text.find_first_of(".eEnN") == std::string::npos && std::abs(value) < 9.2e18) {
              return static_cast<long long>(value);
            }
            return value;
          }
        } catch (const std::exception&) {
        }
      }
      return text;
    }
    default:
      return nullptr;
  }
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

}  // namespace

json parse_config_document(const std::string& text, const std::string& source, const std::string& what) {
  json doc;
  try {
    doc = looks_like_yaml(text, source) ? yaml_to_json(YAML::Load(text)) : json::parse(text);
  } catch (const std::exception& e) {
    throw FormatError(source + ": not a valid " + what + ": " + e.what());
  }
  if (!doc.is_object()) throw FormatError(source + ": a " + what + " must be a JSON/YAML object");
  return doc;
}

}  // namespace omniprof
