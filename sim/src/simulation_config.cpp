#include "omniprof/io/sensor_file.hpp"
#include "omniprof/sim/simulation_config.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "omniprof/io/atomic_file.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

// Reads one JSON object section, naming every key in errors and refusing unknown
// keys (a typo in a scene file would otherwise silently keep a default).
class Section {
 public:
  Section(const json& node, std::string prefix, std::set<std::string> known) : prefix_(std::move(prefix)) {
    if (!node.is_object()) throw ConfigError(prefix_, "expected an object");
    node_ = &node;
    for (const auto& [key, value] : node.items()) {
      if (known.count(key) == 0) throw ConfigError(name(key), "unknown key");
    }
  }

  std::string name(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  const json* find(const std::string& key) const {
    const auto it = node_->find(key);
    return it == node_->end() ? nullptr : &*it;
  }

  void number(const std::string& key, double& out) const {
    if (const json* v = find(key)) out = as_number(*v, name(key));
  }
  void integer(const std::string& key, int& out) const {
    if (const json* v = find(key)) {
      const double d = as_number(*v, name(key));
      if (d != std::floor(d) || std::abs(d) > 1e9) throw ConfigError(name(key), "expected an integer");
      out = static_cast<int>(d);
    }
  }
  void boolean(const std::string& key, bool& out) const {
    if (const json* v = find(key)) {
      if (!v->is_boolean()) throw ConfigError(name(key), "expected true or false");
      out = v->get<bool>();
    }
  }
  void numbers(const std::string& key, std::vector<double>& out) const {
    if (const json* v = find(key)) {
      if (!v->is_array() || v->empty()) throw ConfigError(name(key), "expected a non-empty array of numbers");
      out.clear();
      for (std::size_t i = 0; i < v->size(); ++i) {
        out.push_back(as_number((*v)[i], name(key) + "[" + std::to_string(i) + "]"));
      }
    }
  }
  void vector2(const std::string& key, Eigen::Vector2d& out) const {
    if (const json* v = find(key)) {
      if (!v->is_array() || v->size() != 2) throw ConfigError(name(key), "expected an array of 2 numbers");
      out = {as_number((*v)[0], name(key) + "[0]"), as_number((*v)[1], name(key) + "[1]")};
    }
  }

  static double as_number(const json& v, const std::string& key) {
    if (!v.is_number()) throw ConfigError(key, std::string("expected a number, got ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw ConfigError(key, "value is not finite");
    return d;
  }

 private:
  const json* node_ = nullptr;
  std::string prefix_;
};

void apply_truth(SensorConfig& truth, const json& node) {
  const Section s(node, "truth", {"focal_length", "curvature", "baseline", "center", "magnification", "pixel_size"});
  if (s.find("focal_length") && s.find("curvature")) {
    throw ConfigError("truth.focal_length", "give at most one of truth.focal_length and truth.curvature");
  }
  s.number("focal_length", truth.focal_length);
  if (s.find("curvature")) {
    double a = 0;
    s.number("curvature", a);
    if (!(a > 0)) throw ConfigError("truth.curvature", "must be positive (1/m)");
    truth.focal_length = 1.0 / (4.0 * a);
  }
  s.number("baseline", truth.baseline);
  s.vector2("center", truth.center);
  s.number("magnification", truth.magnification);
  s.number("pixel_size", truth.camera.pixel_size);
}

void apply_sections(SimulationConfig& c, const json& doc, const std::string& source) {
  const Section top(doc, "", {"scene", "seed", "frames", "frame_rate", "sensor", "truth", "render", "drive",
                              "corridor", "pipe", "board", "strips", "mirror"});
  if (const json* seed = top.find("seed")) {
    if (!seed->is_number_unsigned() && !(seed->is_number_integer() && seed->get<long long>() >= 0)) {
      throw ConfigError("seed", "expected a non-negative integer");
    }
    c.seed = seed->get<std::uint64_t>();
  }
  top.integer("frames", c.frames);
  top.number("frame_rate", c.frame_rate);
  if (const json* sensor = top.find("sensor")) {
    // A full sensor file; the truth follows it except where "truth" says otherwise.
    const SensorConfig nominal = parse_sensor_config(sensor->dump(), source + " (sensor)");
    const bool same = c.truth.focal_length == c.sensor.focal_length && c.truth.baseline == c.sensor.baseline;
    SensorConfig truth = nominal;
    if (!same) {
      truth.focal_length = c.truth.focal_length;
      truth.baseline = c.truth.baseline;
    }
    c.sensor = nominal;
    c.truth = truth;
  }
  if (const json* truth = top.find("truth")) apply_truth(c.truth, *truth);
  if (const json* node = top.find("render")) {
    const Section s(*node, "render", {"bit_depth", "line_sigma", "line_peak", "ambient", "outside_level",
                                      "read_noise", "lens_radius", "lens_level", "rim_radius", "edge_blur",
                                      "focus_radius", "defocus_rate", "occlusion"});
    auto& r = c.render;
    s.integer("bit_depth", r.bit_depth);
    s.number("line_sigma", r.line_sigma);
    s.number("line_peak", r.line_peak);
    s.number("ambient", r.ambient);
    s.number("outside_level", r.outside_level);
    s.number("read_noise", r.read_noise);
    s.number("lens_radius", r.lens_radius);
    s.number("lens_level", r.lens_level);
    s.number("rim_radius", r.rim_radius);
    s.number("edge_blur", r.edge_blur);
    s.number("focus_radius", r.focus_radius);
    s.number("defocus_rate", r.defocus_rate);
    s.boolean("occlusion", r.occlusion);
  }
  if (const json* node = top.find("drive")) {
    const Section s(*node, "drive", {"speed", "frame_spacing", "wander_amplitude", "wander_wavelength",
                                     "odometry_rate", "start_x", "sensor_height", "sensor_forward"});
    auto& d = c.drive;
    s.number("speed", d.speed);
    s.number("frame_spacing", d.frame_spacing);
    s.number("wander_amplitude", d.wander_amplitude);
    s.number("wander_wavelength", d.wander_wavelength);
    s.number("odometry_rate", d.odometry_rate);
    s.number("start_x", d.start_x);
    s.number("sensor_height", d.sensor_height);
    s.number("sensor_forward", d.sensor_forward);
  }
  if (const json* node = top.find("corridor")) {
    const Section s(*node, "corridor", {"width", "height", "objects"});
    s.number("width", c.corridor.width);
    s.number("height", c.corridor.height);
    s.boolean("objects", c.corridor.objects);
  }
  if (const json* node = top.find("pipe")) {
    const Section s(*node, "pipe", {"radius", "axis_offset"});
    s.number("radius", c.pipe.radius);
    s.vector2("axis_offset", c.pipe.axis_offset);
  }
  if (const json* node = top.find("board")) {
    const Section s(*node, "board", {"side", "distances", "alphas_deg", "tilt_deg", "offset"});
    s.number("side", c.board.side);
    s.numbers("distances", c.board.distances);
    s.numbers("alphas_deg", c.board.alphas_deg);
    s.number("tilt_deg", c.board.tilt_deg);
    s.number("offset", c.board.offset);
  }
  if (const json* node = top.find("strips")) {
    const Section s(*node, "strips", {"thickness", "depth", "length", "laths", "positions", "step"});
    s.number("thickness", c.strips.thickness);
    s.number("depth", c.strips.depth);
    s.number("length", c.strips.length);
    s.integer("positions", c.strips.positions);
    s.number("step", c.strips.step);
    if (const json* laths = s.find("laths")) {
      if (!laths->is_array() || laths->empty()) throw ConfigError("strips.laths", "expected a non-empty array");
      c.strips.laths.clear();
      for (std::size_t i = 0; i < laths->size(); ++i) {
        const Section l((*laths)[i], "strips.laths[" + std::to_string(i) + "]", {"distance", "phi_deg"});
        Lath lath;
        l.number("distance", lath.distance);
        l.number("phi_deg", lath.phi_deg);
        c.strips.laths.push_back(lath);
      }
    }
  }
  if (const json* node = top.find("mirror")) {
    const Section s(*node, "mirror", {"center_offset", "radius", "tilt_deg", "angle_deg", "level"});
    s.vector2("center_offset", c.mirror.center_offset);
    s.number("radius", c.mirror.radius);
    s.number("tilt_deg", c.mirror.tilt_deg);
    s.number("angle_deg", c.mirror.angle_deg);
    s.number("level", c.mirror.level);
  }
}

void require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) throw ConfigError(key, message);
}

}  // namespace

const std::vector<std::string>& simulation_scenes() {
  static const std::vector<std::string> names{"corridor", "pipe", "board", "strips", "mirror"};
  return names;
}

SimulationConfig default_simulation_config(const std::string& scene) {
  const auto& names = simulation_scenes();
  if (std::find(names.begin(), names.end(), scene) == names.end()) {
    throw ConfigError("scene", "unknown scene '" + scene + "' (known: corridor, pipe, board, strips, mirror)");
  }
  SimulationConfig c;
  c.scene = scene;
  c.sensor = default_sensor_config();
  c.truth = c.sensor;
  if (scene == "board" || scene == "strips") {
    c.truth.focal_length = 0.005166;  // paper Table 5
    c.truth.baseline = 0.70212;
  }
  for (double d = 0.8; d <= 2.8 + 1e-9; d += 0.2) c.board.distances.push_back(d);
  c.board.alphas_deg = {25.96, 15.92, 6.98, -5.44};  // paper Table 6
  c.strips.laths = {{0.9, 10.0}, {1.3, 45.0}, {1.1, 85.0}, {1.6, 120.0}, {1.2, 160.0}, {1.0, 200.0}};
  return c;
}

void apply_simulation_json(SimulationConfig& config, const std::string& json_text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const std::exception& e) {
    throw FormatError(source + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object()) throw FormatError(source + ": a scene file must be a JSON object");
  try {
    if (const auto it = doc.find("scene"); it != doc.end()) {
      if (!it->is_string()) throw ConfigError("scene", "expected a string");
      if (it->get<std::string>() != config.scene) config = default_simulation_config(it->get<std::string>());
    }
    apply_sections(config, doc, source);
  } catch (const ConfigError& e) {
    throw ConfigError(e.key(), source + ": " + e.what());
  }
  validate(config);
}

SimulationConfig load_simulation_config(const std::string& scene, const std::string& json_path) {
  SimulationConfig config = default_simulation_config(scene);
  apply_simulation_json(config, read_text_file(json_path), json_path);
  return config;
}

void validate(const SimulationConfig& c) {
  validate(c.sensor);
  validate(c.truth);
  require(c.truth.camera.width == c.sensor.camera.width && c.truth.camera.height == c.sensor.camera.height,
          "truth", "the true and the nominal camera must have the same size");
  require(c.frames >= 0, "frames", "must be >= 0");
  require(std::isfinite(c.frame_rate) && c.frame_rate >= 0, "frame_rate", "must be >= 0");
  const auto& r = c.render;
  require(r.bit_depth == 8 || r.bit_depth == 12 || r.bit_depth == 16, "render.bit_depth", "must be 8, 12 or 16");
  require(r.line_sigma >= 0.3 && r.line_sigma <= 50, "render.line_sigma", "must be between 0.3 and 50 pixels");
  require(r.line_peak >= 0, "render.line_peak", "must be >= 0");
  require(r.ambient >= 0 && r.outside_level >= 0 && r.lens_level >= 0, "render.ambient",
          "grey levels must be >= 0");
  require(r.read_noise >= 0, "render.read_noise", "must be >= 0");
  require(r.lens_radius >= 0, "render.lens_radius", "must be >= 0");
  require(r.rim_radius >= 0, "render.rim_radius", "must be >= 0");
  require(r.edge_blur >= 0, "render.edge_blur", "must be >= 0");
  require(r.defocus_rate >= 0 && r.defocus_rate <= 1, "render.defocus_rate", "must be between 0 and 1");
  require(r.focus_radius >= 0, "render.focus_radius", "must be >= 0");
  const auto& d = c.drive;
  require(d.speed > 0, "drive.speed", "must be > 0");
  require(d.frame_spacing > 0, "drive.frame_spacing", "must be > 0");
  require(d.wander_wavelength > 0, "drive.wander_wavelength", "must be > 0");
  require(std::abs(d.wander_amplitude) < d.wander_wavelength / 8, "drive.wander_amplitude",
          "must be well below the wavelength");
  require(d.odometry_rate > 0, "drive.odometry_rate", "must be > 0");
  require(c.corridor.width > 0.2 && c.corridor.height > 0.2, "corridor.width", "corridor must be at least 0.2 m");
  require(d.sensor_height > 0 && d.sensor_height < c.corridor.height, "drive.sensor_height",
          "must lie between floor and ceiling");
  require(c.pipe.radius > 0.1, "pipe.radius", "must be > 0.1 m");
  require(c.pipe.axis_offset.norm() < c.pipe.radius / 2, "pipe.axis_offset", "must be less than half the radius");
  require(c.board.side > 0, "board.side", "must be > 0");
  require(!c.board.distances.empty(), "board.distances", "must not be empty");
  require(!c.board.alphas_deg.empty(), "board.alphas_deg", "must not be empty");
  for (double dist : c.board.distances) {
    require(dist > c.board.side, "board.distances", "every distance must exceed the board side");
  }
  require(std::abs(c.board.tilt_deg) < 80, "board.tilt_deg", "must be within +-80 degrees");
  require(std::abs(c.board.offset) < c.board.side / 2, "board.offset", "must be within half the side");
  require(c.strips.thickness > 0 && c.strips.depth > 0 && c.strips.length > 0, "strips.thickness",
          "lath sizes must be > 0");
  require(!c.strips.laths.empty(), "strips.laths", "must not be empty");
  for (const auto& l : c.strips.laths) require(l.distance > 0.1, "strips.laths", "distances must exceed 0.1 m");
  require(c.strips.positions >= 1, "strips.positions", "must be >= 1");
  require(c.strips.step >= 0, "strips.step", "must be >= 0");
  require(c.mirror.radius > 10, "mirror.radius", "must be > 10 pixels");
  require(c.mirror.tilt_deg >= 0 && c.mirror.tilt_deg < 60, "mirror.tilt_deg", "must be in [0, 60) degrees");
  require(c.mirror.level >= 0, "mirror.level", "must be >= 0");
}

int simulation_frame_count(const SimulationConfig& c) {
  if (c.frames > 0) return c.frames;
  if (c.scene == "corridor") return 400;
  if (c.scene == "pipe") return 200;
  if (c.scene == "board") return static_cast<int>(c.board.distances.size() * c.board.alphas_deg.size());
  if (c.scene == "strips") return 2 * c.strips.positions;
  return 5;  // mirror
}

}  // namespace omniprof
