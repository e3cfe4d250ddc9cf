#include "omniprof/acquisition/acquisition_options.hpp"

#include "config_document.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

std::string scalar_text(const std::string& key, const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return v.dump();
  throw ConfigError("acquisition." + key, "must be a string, number or boolean, not " + v.dump());
}

}  // namespace

SourceOptions load_acquisition_options(const std::filesystem::path& config) {
  const nlohmann::json doc = parse_config_document(read_text_file(config), config.string(), "capture config");
  SourceOptions options;
  const auto it = doc.find("acquisition");
  if (it == doc.end() || it->is_null()) return options;
  if (!it->is_object()) throw ConfigError("acquisition", config.string() + ": must be an object of source options");
  for (const auto& [key, value] : it->items()) options[key] = scalar_text(key, value);
  return options;
}

}  // namespace omniprof
