// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/acquisition/exposure_options.hpp"

#include <cmath>
#include <stdexcept>

#include "config_document.hpp"
#include "config_reader.hpp"
#include "omniprof/core/errors.hpp"
#include "sensor_document.hpp"

namespace omniprof {
namespace {

void read_pair(const ConfigNode& node, std::string_view name, double& low, double& high) {
  if (const auto v = node.find(name)) {
    const auto pair = v->numbers_of<2>();
    low = pair[0];
    high = pair[1];
  }
}

void read_exposure(const ConfigNode& e, ExposureControlConfig& c) {
  e.expect_keys({"mode", "target", "percentile", "saturated_max", "range", "gain_range", "loop_gain",
                 "deadband", "max_step", "min_line_share", "search_factor", "rays", "cycle_us",
                 "cycle_length"});
  if (const auto mode = e.find("mode"))
    c.mode = parse_exposure_mode(mode->choice({"off", "auto", "multiple"}));
  e.read("target", c.target);
  e.read("percentile", c.percentile);
  e.read("saturated_max", c.saturated_max);
  read_pair(e, "range", c.min_us, c.max_us);
  read_pair(e, "gain_range", c.min_gain_db, c.max_gain_db);
  e.read("loop_gain", c.loop_gain);
  e.read("deadband", c.deadband);
  e.read("max_step", c.max_step);
  e.read("min_line_share", c.min_line_share);
  e.read("search_factor", c.search_factor);
  if (const auto rays = e.find("rays")) {
    if (rays->size() != 2) rays->fail("expected [BEGIN, END]");
    c.ray_begin = static_cast<int>((*rays)[0].integer({0, 1 << 20}));
    c.ray_end = static_cast<int>((*rays)[1].integer({0, 1 << 20}));
  }
  e.read("cycle_us", c.cycle_us);
  e.read("cycle_length", c.cycle_length);
}

}  // namespace

ExposureControlConfig load_exposure_config(const std::filesystem::path& config, ExposureControlConfig base) {
  const nlohmann::json doc = load_config_document(config, "capture config");
  return with_config_source(config.string(), [&] {
    const ConfigNode root(doc, "");
    check_sensor_sections(root);  // a misspelt "exposure" must not read as "no exposure settings"
    const auto exposure = root.find("exposure");
    if (!exposure || exposure->value().is_null()) return base;
    if (!exposure->value().is_object()) exposure->fail("must be an object (docs/capture.md)");
    read_exposure(*exposure, base);
    validate(base);
    return base;
  });
}

void parse_exposure_range(const std::string& text, ExposureControlConfig& config, const std::string& key) {
  const auto colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument(text);
    std::size_t used_min = 0, used_max = 0;
    const std::string min_text = text.substr(0, colon), max_text = text.substr(colon + 1);
    const double min = std::stod(min_text, &used_min);
    const double max = std::stod(max_text, &used_max);
    if (used_min != min_text.size() || used_max != max_text.size() || !(min > 0) || !(max >= min) ||
        !std::isfinite(max)) {
      throw std::invalid_argument(text);
    }
    config.min_us = min;
    config.max_us = max;
  } catch (const std::exception&) {
    throw ConfigError(key, "'" + text + "' is not MIN:MAX in microseconds with 0 < MIN <= MAX");
  }
}

}  // namespace omniprof
