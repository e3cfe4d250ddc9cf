// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/acquisition/acquisition_options.hpp"

#include "config_document.hpp"
#include "config_reader.hpp"
#include "omniprof/core/errors.hpp"
#include "sensor_document.hpp"

namespace omniprof {

SourceOptions load_acquisition_options(const std::filesystem::path& config) {
  const nlohmann::json doc = load_config_document(config, "capture config");
  return with_config_source(config.string(), [&] {
    const ConfigNode root(doc, "");
    check_sensor_sections(root);  // a misspelt "acquisition" must not read as "no options"
    SourceOptions options;
    const auto acquisition = root.find("acquisition");
    if (!acquisition || acquisition->value().is_null()) return options;
    if (!acquisition->value().is_object()) acquisition->fail("must be an object of source options");
    for (const std::string& key : acquisition->keys()) options[key] = acquisition->at(key).text();
    return options;
  });
}

std::unique_ptr<FrameSource> open_capture_source(const std::string& uri, const std::filesystem::path& config,
                                                 const SourceOptions& overrides) {
  SourceOptions options;
  if (!config.empty()) {
    options = load_acquisition_options(config);
    if (uri.starts_with("aravis:"))
      options["sensor"] = config.string();  // the sensor keys live in the same file
  }
  for (const auto& [key, value] : overrides) options[key] = value;
  return open_source(uri, options);
}

}  // namespace omniprof
