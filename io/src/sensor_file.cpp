#include "omniprof/io/sensor_file.hpp"

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "config_document.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

// Walks the document by dotted key so every error names the full key.
class Reader {
 public:
  explicit Reader(const json& root) : root_(root) {}

  const json* find(const std::string& key) const {
    const json* node = &root_;
    std::size_t start = 0;
    while (true) {
      const auto dot = key.find('.', start);
      const auto part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!node->is_object()) throw ConfigError(key, "expected an object above this key");
      const auto it = node->find(part);
      if (it == node->end()) return nullptr;
      node = &*it;
      if (dot == std::string::npos) return node;
      start = dot + 1;
    }
  }

  const json& require(const std::string& key) const {
    const json* node = find(key);
    if (node == nullptr) throw ConfigError(key, "missing required key");
    return *node;
  }

  static double number(const json& node, const std::string& key) {
    if (!node.is_number()) throw ConfigError(key, "expected a number, got " + type_of(node));
    const double value = node.get<double>();
    if (!std::isfinite(value)) throw ConfigError(key, "value is not finite");
    return value;
  }

  static int integer(const json& node, const std::string& key) {
    const double value = number(node, key);
    if (value != std::floor(value) || std::abs(value) > 1e9) {
      throw ConfigError(key, "expected an integer, got " + node.dump());
    }
    return static_cast<int>(value);
  }

  template <std::size_t N>
  static std::array<double, N> array(const json& node, const std::string& key) {
    if (!node.is_array() || node.size() != N) {
      throw ConfigError(key, "expected an array of " + std::to_string(N) + " numbers");
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = number(node[i], key + "[" + std::to_string(i) + "]");
    return out;
  }

  double number(const std::string& key) const { return number(require(key), key); }
  double number_or(const std::string& key, double fallback) const {
    const json* node = find(key);
    return node == nullptr ? fallback : number(*node, key);
  }
  int integer(const std::string& key) const { return integer(require(key), key); }
  int integer_or(const std::string& key, int fallback) const {
    const json* node = find(key);
    return node == nullptr ? fallback : integer(*node, key);
  }

 private:
  static std::string type_of(const json& node) {
    // NaN and Inf are not JSON; nlohmann parses them as null only if written so.
    return node.type_name();
  }
  const json& root_;
};

}  // namespace

SensorConfig parse_sensor_config(const std::string& text, const std::string& source) {
  const json doc = parse_config_document(text, source, "sensor file");

  try {
    const Reader r(doc);
    SensorConfig c;
    if (const json* format = r.find("format")) {
      if (!format->is_string()) throw ConfigError("format", "expected a string");
      c.format = format->get<std::string>();
      if (c.format.rfind("omniprof-sensor/", 0) != 0) {
        throw ConfigError("format", "unknown format '" + c.format + "'");
      }
    }
    c.camera.width = r.integer("camera.width");
    c.camera.height = r.integer("camera.height");
    c.camera.pixel_size = r.number("camera.pixel_size");
    c.camera.bit_depth = r.integer_or("camera.bit_depth", 0);
    c.magnification = r.number("lens.magnification");

    const json* focal = r.find("mirror.focal_length");
    const json* curvature = r.find("mirror.curvature");
    if ((focal == nullptr) == (curvature == nullptr)) {
      throw ConfigError("mirror.focal_length",
                        "give exactly one of mirror.focal_length and mirror.curvature");
    }
    if (focal != nullptr) {
      c.focal_length = Reader::number(*focal, "mirror.focal_length");
    } else {
      const double a = Reader::number(*curvature, "mirror.curvature");
      if (a <= 0) throw ConfigError("mirror.curvature", "must be a positive number (1/m)");
      c.focal_length = 1.0 / (4.0 * a);
    }
    const auto center = Reader::array<2>(r.require("mirror.center"), "mirror.center");
    c.center = {center[0], center[1]};
    c.baseline = r.number("laser.baseline");
    if (const json* fan = r.find("laser.fan")) {
      const auto f = Reader::array<2>(*fan, "laser.fan");
      c.fan_start_deg = f[0];
      c.fan_end_deg = f[1];
    }
    c.extraction.rays = r.integer_or("extraction.rays", c.extraction.rays);
    c.extraction.threshold = r.number_or("extraction.threshold", c.extraction.threshold);
    c.extraction.r_min = r.number_or("extraction.r_min", c.extraction.r_min);
    c.extraction.r_max = r.number_or("extraction.r_max", c.camera.height / 2.0);
    if (const json* t = r.find("mount.translation")) {
      const auto v = Reader::array<3>(*t, "mount.translation");
      c.mount.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (const json* q = r.find("mount.rotation")) {
      const auto v = Reader::array<4>(*q, "mount.rotation");
      Eigen::Quaterniond quat(v[0], v[1], v[2], v[3]);
      const double norm = quat.norm();
      if (std::abs(norm - 1.0) > 1e-6) {
        throw ConfigError("mount.rotation", "quaternion [w, x, y, z] must have unit norm (has " +
                                                std::to_string(norm) + ")");
      }
      c.mount.linear() = quat.normalized().toRotationMatrix();
    }
    validate(c);
    return c;
  } catch (const ConfigError& e) {
    throw ConfigError(e.key(), source + ": " + std::string(e.what()).substr(e.key().size() + 2));
  }
}

SensorConfig load_sensor_config(const std::filesystem::path& path) {
  return parse_sensor_config(read_text_file(path), path.string());
}

std::string to_json(const SensorConfig& c) {
  const Eigen::Quaterniond q(c.mount.linear());
  const auto& t = c.mount.translation();
  json doc = {
      {"format", c.format},
      {"camera", {{"width", c.camera.width}, {"height", c.camera.height}, {"pixel_size", c.camera.pixel_size}}},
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
