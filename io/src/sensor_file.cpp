// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/sensor_file.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "config_document.hpp"
#include "known_names.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "sensor_document.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

// The sections OmniProf defines: inside them every key must be known.
const std::vector<std::string_view> kSections = {"format", "camera",     "lens", "mirror",
                                                 "laser",  "extraction", "mount"};
// Sections that other OmniProf readers take from the same file (the capture config).
const std::vector<std::string_view> kSharedSections = {"acquisition", "exposure"};

void read_camera(const ConfigNode& camera, CameraGeometry& out) {
  camera.expect_keys({"width", "height", "pixel_size", "bit_depth"});
  out.width = static_cast<int>(camera.at("width").integer());
  out.height = static_cast<int>(camera.at("height").integer());
  out.pixel_size = camera.at("pixel_size").number();
  camera.read("bit_depth", out.bit_depth);
}

void read_mirror(const ConfigNode& mirror, SensorConfig& c) {
  mirror.expect_keys({"focal_length", "curvature", "center"});
  const auto focal = mirror.find("focal_length");
  const auto curvature = mirror.find("curvature");
  if (focal.has_value() == curvature.has_value()) {
    throw ConfigError(mirror.key_of("focal_length"), "give exactly one of " + mirror.key_of("focal_length") +
                                                         " and " + mirror.key_of("curvature"));
  }
  if (focal) {
    c.focal_length = focal->number();
  } else {
    const double a = curvature->number();
    if (a <= 0) curvature->fail("must be a positive number (1/m)");
    c.focal_length = 1.0 / (4.0 * a);
  }
  const auto center = mirror.at("center").numbers_of<2>();
  c.center = {center[0], center[1]};
}

void read_laser(const ConfigNode& laser, SensorConfig& c) {
  laser.expect_keys({"baseline", "fan"});
  c.baseline = laser.at("baseline").number();
  if (const auto fan = laser.find("fan")) {
    const auto f = fan->numbers_of<2>();
    c.fan_start_deg = f[0];
    c.fan_end_deg = f[1];
  }
}

void read_extraction(const ConfigNode& extraction, ExtractionSettings& out) {
  extraction.expect_keys({"rays", "threshold", "r_min", "r_max"});
  extraction.read("rays", out.rays);
  extraction.read("threshold", out.threshold);
  extraction.read("r_min", out.r_min);
  extraction.read("r_max", out.r_max);
}

void read_mount(const ConfigNode& mount, Eigen::Isometry3d& out) {
  mount.expect_keys({"translation", "rotation"});
  if (const auto t = mount.find("translation")) {
    const auto v = t->numbers_of<3>();
    out.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (const auto q = mount.find("rotation")) {
    const auto v = q->numbers_of<4>();
    const Eigen::Quaterniond quat(v[0], v[1], v[2], v[3]);
    if (std::abs(quat.norm() - 1.0) > 1e-6) {
      q->fail("quaternion [w, x, y, z] must have unit norm (has " + std::to_string(quat.norm()) + ")");
    }
    out.linear() = quat.normalized().toRotationMatrix();
  }
}

bool contains(const std::vector<std::string_view>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

void check_sensor_sections(const ConfigNode& root) {
  std::vector<std::string_view> all = kSections;
  all.insert(all.end(), kSharedSections.begin(), kSharedSections.end());
  for (const std::string& name : root.keys()) {
    if (contains(all, name)) continue;
    if (const auto near = nearest_name(name, all)) {
      throw ConfigError(root.key_of(name),
                        "unknown section; did you mean '" + root.key_of(*near) +
                            "'? (other tools' sections are ignored unless this close to one "
                            "of OmniProf's)");
    }
  }
}

SensorConfig read_sensor_config(const ConfigNode& root) {
  check_sensor_sections(root);
  SensorConfig c;
  root.read("format", c.format);
  read_camera(root.at("camera"), c.camera);
  const ConfigNode lens = root.at("lens");
  lens.expect_keys({"magnification"});
  c.magnification = lens.at("magnification").number();
  read_mirror(root.at("mirror"), c);
  read_laser(root.at("laser"), c);
  c.extraction.r_max = c.camera.height / 2.0;
  if (const auto extraction = root.find("extraction")) read_extraction(*extraction, c.extraction);
  if (const auto mount = root.find("mount")) read_mount(*mount, c.mount);
  try {
    validate(c);
  } catch (const ConfigError& e) {
    if (root.key().empty()) throw;
    throw ConfigError(root.key_of(e.key()), std::string(e.what()).substr(e.key().size() + 2));
  }
  return c;
}

SensorConfig parse_sensor_config(const std::string& text, const std::string& source) {
  const json doc = parse_config_document(text, source, "sensor file");
  return with_config_source(source, [&] { return read_sensor_config(ConfigNode(doc, "")); });
}

SensorConfig load_sensor_config(const std::filesystem::path& path) {
  const json doc = load_config_document(path, "sensor file");
  return with_config_source(path.string(), [&] { return read_sensor_config(ConfigNode(doc, "")); });
}

std::string to_json(const SensorConfig& c) {
  const Eigen::Quaterniond q(c.mount.linear());
  const auto& t = c.mount.translation();
  json doc = {
      {"format", c.format},
      {"camera",
       {{"width", c.camera.width}, {"height", c.camera.height}, {"pixel_size", c.camera.pixel_size}}},
      {"lens", {{"magnification", c.magnification}}},
      {"mirror", {{"focal_length", c.focal_length}, {"center", {c.center.x(), c.center.y()}}}},
      {"laser", {{"baseline", c.baseline}, {"fan", {c.fan_start_deg, c.fan_end_deg}}}},
      {"extraction",
       {{"rays", c.extraction.rays},
        {"threshold", c.extraction.threshold},
        {"r_min", c.extraction.r_min},
        {"r_max", c.extraction.r_max}}},
      {"mount", {{"translation", {t.x(), t.y(), t.z()}}, {"rotation", {q.w(), q.x(), q.y(), q.z()}}}},
  };
  if (c.camera.bit_depth != 0) doc["camera"]["bit_depth"] = c.camera.bit_depth;
  return doc.dump(2) + "\n";
}

void save_sensor_config(const SensorConfig& config, const std::filesystem::path& path) {
  validate(config);
  write_file_atomically(path, to_json(config));
}

}  // namespace omniprof
