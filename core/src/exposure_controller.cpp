// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/exposure_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "number_text.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

double gain_factor(double gain_db) { return std::pow(10.0, gain_db / 20.0); }

void require(bool ok, const char* key, const std::string& message) {
  if (!ok) throw ConfigError(key, message);
}

}  // namespace

ExposureMode parse_exposure_mode(const std::string& text, const std::string& key) {
  if (text == "off") return ExposureMode::Off;
  if (text == "auto") return ExposureMode::Auto;
  if (text == "multiple") return ExposureMode::Multiple;
  throw ConfigError(key, "'" + text + "' is not one of off, auto, multiple");
}

const char* to_string(ExposureMode mode) {
  switch (mode) {
    case ExposureMode::Auto:
      return "auto";
    case ExposureMode::Multiple:
      return "multiple";
    case ExposureMode::Off:
      break;
  }
  return "off";
}

void validate(const ExposureControlConfig& c) {
  require(c.target > 0 && c.target <= 1, "exposure.target", "must be in (0, 1] (a fraction of full scale)");
  require(c.percentile > 0 && c.percentile <= 1, "exposure.percentile", "must be in (0, 1]");
  require(c.saturated_max >= 0 && c.saturated_max < 1, "exposure.saturated_max", "must be in [0, 1)");
  require(c.min_us > 0 && c.max_us >= c.min_us, "exposure.range", "needs 0 < MIN <= MAX (microseconds)");
  require(c.max_gain_db >= c.min_gain_db, "exposure.gain_range", "needs MIN <= MAX (dB)");
  require(c.loop_gain > 0 && c.loop_gain < 2, "exposure.loop_gain", "must be in (0, 2), the stable range");
  require(c.deadband >= 0 && c.deadband < 0.5, "exposure.deadband", "must be in [0, 0.5)");
  require(c.max_step > 1, "exposure.max_step", "must be above 1");
  require(c.min_line_share > 0 && c.min_line_share <= 1, "exposure.min_line_share", "must be in (0, 1]");
  require(c.search_factor > 1, "exposure.search_factor", "must be above 1");
  require(c.ray_begin >= 0 && (c.ray_end == 0 || c.ray_end > c.ray_begin), "exposure.rays",
          "needs 0 <= BEGIN < END (END 0: every ray)");
  require(c.cycle_us.empty() || (c.cycle_us.size() >= 2 && c.cycle_us.size() <= 5), "exposure.cycle",
          "holds 2 to 5 exposures");
  for (std::size_t i = 0; i < c.cycle_us.size(); ++i) {
    require(c.cycle_us[i] > 0 && (i == 0 || c.cycle_us[i] > c.cycle_us[i - 1]), "exposure.cycle",
            "exposures must be positive and increasing");
  }
  require(c.cycle_length >= 2 && c.cycle_length <= 5, "exposure.cycle_length", "must be 2 to 5");
}

LineMeasure measure_line(const Profile& profile, int full_scale, const ExposureControlConfig& c,
                         std::vector<float>& scratch) {
  LineMeasure m;
  const int end = c.ray_end > 0 ? c.ray_end : profile.rays_total;
  const bool whole = c.ray_begin == 0 && end >= profile.rays_total;
  scratch.clear();
  int saturated = 0;
  for (const Peak& p : profile.peaks) {
    if (p.ray < c.ray_begin || p.ray >= end) continue;
    scratch.push_back(p.intensity);
    saturated += p.saturated ? 1 : 0;
  }
  // In-fan rays of the region: the profile counts them for the whole fan only; a region
  // counts its peaks against its own width within the fan.
  m.rays = whole ? profile.rays_in_fan : std::min(end - c.ray_begin, profile.rays_in_fan);
  if (m.rays <= 0 || scratch.empty()) return m;
  const auto k =
      static_cast<std::size_t>(std::lround(c.percentile * static_cast<double>(scratch.size() - 1)));
  std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k), scratch.end());
  m.level = static_cast<double>(scratch[k]) / std::max(1, full_scale);
  m.saturated_share = static_cast<double>(saturated) / static_cast<double>(scratch.size());
  m.peak_share = std::min(1.0, static_cast<double>(scratch.size()) / m.rays);
  return m;
}

ExposureController::ExposureController(const ExposureControlConfig& config, const ExposureLimits& limits,
                                       ExposureSetting start)
    : config_(config) {
  validate(config_);
  range_.min_us = std::max(config_.min_us, limits.min_us);
  range_.max_us = std::min(config_.max_us, limits.max_us);
  if (range_.min_us > range_.max_us) {
    throw ConfigError("exposure.range",
                      "[" + number_text(config_.min_us) + ", " + number_text(config_.max_us) +
                          "] us lies outside what the source takes, [" + number_text(limits.min_us) + ", " +
                          number_text(limits.max_us) + "] us");
  }
  // A gain range the source cannot take leaves the gain where the source has it.
  range_.min_gain_db = std::clamp(config_.min_gain_db, limits.min_gain_db, limits.max_gain_db);
  range_.max_gain_db = std::clamp(config_.max_gain_db, range_.min_gain_db, limits.max_gain_db);
  if (start.exposure_us <= 0) start.exposure_us = std::sqrt(range_.min_us * range_.max_us);
  current_ = setting_for(exposure_brightness(start));
}

// Exposure first; gain only once exposure is at its maximum (gain amplifies noise too).
ExposureSetting ExposureController::setting_for(double brightness) const {
  const double base = gain_factor(range_.min_gain_db);
  ExposureSetting s;
  s.exposure_us = std::clamp(brightness / base, range_.min_us, range_.max_us);
  s.gain_db = std::clamp(20.0 * std::log10(std::max(brightness, 1e-12) / s.exposure_us), range_.min_gain_db,
                         range_.max_gain_db);
  return s;
}

// A triangle sweep over the whole range in steps of search_factor: up first (a lost line
// is most often too dark), bouncing at either end.
ExposureSetting ExposureController::search_step() {
  const double low = range_.min_us * gain_factor(range_.min_gain_db);
  const double high = range_.max_us * gain_factor(range_.max_gain_db);
  double b = exposure_brightness(current_);
  if (search_up_ && b >= high * (1 - 1e-9)) {
    search_up_ = false;
  } else if (!search_up_ && b <= low * (1 + 1e-9)) {
    search_up_ = true;
  }
  b = search_up_ ? b * config_.search_factor : b / config_.search_factor;
  current_ = setting_for(std::clamp(b, low, high));
  return current_;
}

ExposureSetting ExposureController::update(const LineMeasure& line, const ExposureSetting& taken) {
  if (line.rays <= 0) return current_;  // nothing in the reference region to judge by
  if (line.peak_share < config_.min_line_share) {
    if (!searching_) search_up_ = true;
    searching_ = true;
    return search_step();
  }
  searching_ = false;
  const double base = exposure_brightness(taken.exposure_us > 0 ? taken : current_);
  double factor = 1;
  if (line.saturated_share > config_.saturated_max) {
    // The level is clipped, so it understates how much too bright the line is: step down
    // by the share that is clipped (all of it: the largest step).
    factor = std::clamp(1.0 - line.saturated_share, 1.0 / config_.max_step, 0.8);
  } else {
    const double error = std::log(config_.target / std::max(line.level, 1e-6));
    // Close enough: the setting stays (a camera that quantises would otherwise hop between
    // two neighbouring steps, and every change costs frames of unknown exposure).
    if (std::abs(error) <= std::log1p(config_.deadband)) return current_;
    factor = std::exp(config_.loop_gain * error);
  }
  factor = std::clamp(factor, 1.0 / config_.max_step, config_.max_step);
  current_ = setting_for(base * factor);
  return current_;
}

std::vector<double> exposure_cycle(const ExposureControlConfig& c, const ExposureLimits& limits) {
  validate(c);
  std::vector<double> cycle = c.cycle_us;
  if (cycle.empty()) {
    const double low = std::max(c.min_us, limits.min_us);
    const double high = std::min(c.max_us, limits.max_us);
    for (int k = 0; k < c.cycle_length; ++k) {
      cycle.push_back(low * std::pow(high / low, static_cast<double>(k) / (c.cycle_length - 1)));
    }
  }
  for (double& e : cycle) e = std::clamp(e, limits.min_us, limits.max_us);
  return cycle;
}

}  // namespace omniprof
