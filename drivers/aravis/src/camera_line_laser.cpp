// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/aravis/camera_line_laser.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "omniprof/core/errors.hpp"
#include "omniprof/laser/open_laser.hpp"

namespace omniprof {

CameraLineLaser::CameraLineLaser(AravisSource& camera, CameraLineLaserConfig config)
    : camera_(camera), config_(std::move(config)) {
  if (config_.line.empty()) throw ConfigError("laser", "camera-line: needs a line (camera-line:Line2)");
  const std::vector<std::string> sources = camera_.line_sources(config_.line);
  for (const bool on : {false, true}) {
    const std::string wanted = drive(on).source;
    if (std::find(sources.begin(), sources.end(), wanted) == sources.end()) {
      std::string list;
      for (const std::string& s : sources) list += (list.empty() ? "" : ", ") + s;
      throw ConfigError("LineSource",
                        fmt::format("{} of this camera cannot be driven from '{}' (it offers: {})",
                                    config_.line, wanted, list));
    }
  }
  set_emission(false);
}

CameraLineLaser::~CameraLineLaser() { switch_off(); }

OutputLineDrive CameraLineLaser::drive(bool on) const {
  if (config_.mode == CameraLineMode::Level)
    return {config_.line, config_.user_output, config_.user_output, on};
  return {config_.line, on ? "ExposureActive" : "Off", "", false};
}

std::string CameraLineLaser::describe() const {
  return fmt::format(
      "camera-line:{} ({}) on {}", config_.line,
      config_.mode == CameraLineMode::Level ? "level " + config_.user_output : std::string("strobe"),
      camera_.describe());
}

LaserIdentity CameraLineLaser::identity() {
  const CameraIdentity c = camera_.identity();
  LaserIdentity id;
  id.model = fmt::format("{} {} {}", c.vendor, c.model, config_.line);
  id.serial = c.serial;
  id.firmware = c.firmware;
  return id;
}

bool CameraLineLaser::emitting_locked() {
  const OutputLineDrive now = camera_.read_output_line(config_.line, drive(true).user_output);
  return now == drive(true);
}

void CameraLineLaser::set_emission(bool on) {
  const std::lock_guard lock(mutex_);
  const OutputLineDrive wanted = drive(on);
  camera_.drive_output_line(wanted);
  const OutputLineDrive now = camera_.read_output_line(config_.line, wanted.user_output);
  if (now != wanted) {
    throw DeviceError(fmt::format(
        "{}: switched {} but the camera reports LineSource={}{}", describe(), on ? "on" : "off", now.source,
        wanted.user_output.empty() ? "" : fmt::format(" UserOutputValue={}", now.user_value)));
  }
}

void CameraLineLaser::set_power_mw(double) {
  throw DeviceError(describe() + ": a camera output line has no power control");
}

LaserStatus CameraLineLaser::status() {
  const std::lock_guard lock(mutex_);
  LaserStatus s;
  s.emission = emitting_locked();
  return s;
}

void register_camera_line_laser() {
  static const bool registered = register_laser_scheme("camera-line", [](const Uri& uri,
                                                                         const LaserContext& context) {
    auto* camera = dynamic_cast<AravisSource*>(context.camera);
    if (camera == nullptr) {
      throw ConfigError(
          "laser", "camera-line: drives an output line of the capture camera, so the source must be aravis:");
    }
    CameraLineLaserConfig config;
    if (!uri.target.empty()) config.line = uri.target;
    for (const auto& [key, value] : uri.options) {
      if (key == "mode") {
        if (value == "strobe")
          config.mode = CameraLineMode::Strobe;
        else if (value == "level")
          config.mode = CameraLineMode::Level;
        else
          throw ConfigError("laser.mode", "'" + value + "': use strobe or level");
      } else if (key == "user_output") {
        config.user_output = value;
      } else {
        throw ConfigError("laser." + key, "unknown camera-line: option (known: mode, user_output)");
      }
    }
    return std::unique_ptr<LaserController>(new CameraLineLaser(*camera, config));
  });
  (void)registered;
}

}  // namespace omniprof
