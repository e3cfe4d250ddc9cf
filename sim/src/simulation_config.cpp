// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/sim/simulation_config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "config_document.hpp"
#include "config_reader.hpp"
#include "omniprof/core/errors.hpp"
#include "sensor_document.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

void read_truth(const ConfigNode& node, SensorConfig& truth) {
  node.expect_keys({"focal_length", "curvature", "baseline", "center", "magnification", "pixel_size"});
  const auto curvature = node.find("curvature");
  if (curvature && node.has("focal_length")) {
    throw ConfigError("truth.focal_length", "give at most one of truth.focal_length and truth.curvature");
  }
  node.read("focal_length", truth.focal_length);
  if (curvature) {
    const double a = curvature->number();
    if (!(a > 0)) curvature->fail("must be positive (1/m)");
    truth.focal_length = 1.0 / (4.0 * a);
  }
  node.read("baseline", truth.baseline);
  if (const auto center = node.find("center")) {
    const auto v = center->numbers_of<2>();
    truth.center = {v[0], v[1]};
  }
  node.read("magnification", truth.magnification);
  node.read("pixel_size", truth.camera.pixel_size);
}

void read_vector2(const ConfigNode& node, std::string_view name, Eigen::Vector2d& out) {
  if (const auto v = node.find(name)) {
    const auto a = v->numbers_of<2>();
    out = {a[0], a[1]};
  }
}

void read_sensor(const ConfigNode& node, SimulationConfig& c) {
  // A full sensor file; the truth follows it except where "truth" says otherwise.
  const SensorConfig nominal = read_sensor_config(node);
  const bool same = c.truth.focal_length == c.sensor.focal_length && c.truth.baseline == c.sensor.baseline;
  SensorConfig truth = nominal;
  if (!same) {
    truth.focal_length = c.truth.focal_length;
    truth.baseline = c.truth.baseline;
  }
  c.sensor = nominal;
  c.truth = truth;
}

// The field conditions inside "render" (docs/simulation.md, "Field conditions").
void read_conditions(const ConfigNode& render, FieldConditions& f) {
  if (const auto s = render.find("speckle")) {
    s->expect_keys({"contrast", "correlation"});
    s->read("contrast", f.speckle.contrast);
    s->read("correlation", f.speckle.correlation);
  }
  if (const auto s = render.find("ambient_light")) {
    s->expect_keys({"gradient", "gradient_angle_deg", "lamp_level", "lamp_radius", "lamp_edge",
                    "lamp_spacing", "lamp_phi_deg"});
    auto& a = f.ambient_light;
    s->read("gradient", a.gradient);
    s->read("gradient_angle_deg", a.gradient_angle_deg);
    s->read("lamp_level", a.lamp_level);
    s->read("lamp_radius", a.lamp_radius);
    s->read("lamp_edge", a.lamp_edge);
    s->read("lamp_spacing", a.lamp_spacing);
    s->read("lamp_phi_deg", a.lamp_phi_deg);
  }
  if (const auto s = render.find("reflections")) {
    s->expect_keys(
        {"ghost_level", "ghost_offset", "ghost_start_deg", "ghost_end_deg", "glints", "glint_level"});
    auto& r = f.reflections;
    s->read("ghost_level", r.ghost_level);
    s->read("ghost_offset", r.ghost_offset);
    s->read("ghost_start_deg", r.ghost_start_deg);
    s->read("ghost_end_deg", r.ghost_end_deg);
    s->read("glints", r.glints);
    s->read("glint_level", r.glint_level);
  }
  if (const auto s = render.find("reflectivity")) {
    s->expect_keys({"dark", "bright", "period", "length"});
    s->read("dark", f.reflectivity.dark);
    s->read("bright", f.reflectivity.bright);
    s->read("period", f.reflectivity.period);
    s->read("length", f.reflectivity.length);
  }
  if (const auto s = render.find("defects")) {
    s->expect_keys({"hot_fraction", "dead_fraction"});
    s->read("hot_fraction", f.defects.hot_fraction);
    s->read("dead_fraction", f.defects.dead_fraction);
  }
  render.read("motion_blur", f.motion_blur);
}

void read_render(const ConfigNode& s, RenderSettings& r) {
  s.expect_keys({"bit_depth", "line_sigma", "line_peak", "ambient", "outside_level", "read_noise",
                 "lens_radius", "lens_level", "rim_radius", "edge_blur", "focus_radius", "defocus_rate",
                 "occlusion", "speckle", "ambient_light", "reflections", "reflectivity", "motion_blur",
                 "defects"});
  s.read("bit_depth", r.bit_depth);
  s.read("line_sigma", r.line_sigma);
  s.read("line_peak", r.line_peak);
  s.read("ambient", r.ambient);
  s.read("outside_level", r.outside_level);
  s.read("read_noise", r.read_noise);
  s.read("lens_radius", r.lens_radius);
  s.read("lens_level", r.lens_level);
  s.read("rim_radius", r.rim_radius);
  s.read("edge_blur", r.edge_blur);
  s.read("focus_radius", r.focus_radius);
  s.read("defocus_rate", r.defocus_rate);
  s.read("occlusion", r.occlusion);
  read_conditions(s, r.conditions);
}

void read_drive(const ConfigNode& s, DriveSettings& d) {
  s.expect_keys({"speed", "frame_spacing", "wander_amplitude", "wander_wavelength", "odometry_rate",
                 "start_x", "sensor_height", "sensor_forward"});
  s.read("speed", d.speed);
  s.read("frame_spacing", d.frame_spacing);
  s.read("wander_amplitude", d.wander_amplitude);
  s.read("wander_wavelength", d.wander_wavelength);
  s.read("odometry_rate", d.odometry_rate);
  s.read("start_x", d.start_x);
  s.read("sensor_height", d.sensor_height);
  s.read("sensor_forward", d.sensor_forward);
}

void read_strips(const ConfigNode& s, StripsSettings& strips) {
  s.expect_keys({"thickness", "depth", "length", "laths", "positions", "step"});
  s.read("thickness", strips.thickness);
  s.read("depth", strips.depth);
  s.read("length", strips.length);
  s.read("positions", strips.positions);
  s.read("step", strips.step);
  if (const auto laths = s.find("laths")) {
    if (laths->size() == 0) laths->fail("expected a non-empty array");
    strips.laths.clear();
    for (std::size_t i = 0; i < laths->size(); ++i) {
      const ConfigNode l = (*laths)[i];
      l.expect_keys({"distance", "phi_deg"});
      Lath lath;
      l.read("distance", lath.distance);
      l.read("phi_deg", lath.phi_deg);
      strips.laths.push_back(lath);
    }
  }
}

void read_odometry_error(const ConfigNode& s, OdometryErrorSettings& e) {
  s.expect_keys({"scale", "heading_bias_deg_per_m", "heading_walk_deg", "jitter_position",
                 "jitter_rotation_deg", "slip_rate", "slip_length", "seed"});
  s.read("scale", e.scale);
  s.read("heading_bias_deg_per_m", e.heading_bias_deg_per_m);
  s.read("heading_walk_deg", e.heading_walk_deg);
  s.read("jitter_position", e.jitter_position);
  s.read("jitter_rotation_deg", e.jitter_rotation_deg);
  s.read("slip_rate", e.slip_rate);
  s.read("slip_length", e.slip_length);
  s.read("seed", e.seed);
}

void read_lcorridor(const ConfigNode& s, LCorridorSettings& l) {
  s.expect_keys({"width", "height", "first_leg", "second_leg", "turn_radius", "pillar_spacing",
                 "pillar_width", "pillar_depth"});
  s.read("width", l.width);
  s.read("height", l.height);
  s.read("first_leg", l.first_leg);
  s.read("second_leg", l.second_leg);
  s.read("turn_radius", l.turn_radius);
  s.read("pillar_spacing", l.pillar_spacing);
  s.read("pillar_width", l.pillar_width);
  s.read("pillar_depth", l.pillar_depth);
}

void read_scene_shapes(const ConfigNode& top, SimulationConfig& c) {
  if (const auto s = top.find("corridor")) {
    s->expect_keys({"width", "height", "objects"});
    s->read("width", c.corridor.width);
    s->read("height", c.corridor.height);
    s->read("objects", c.corridor.objects);
  }
  if (const auto s = top.find("lcorridor")) read_lcorridor(*s, c.lcorridor);
  if (const auto s = top.find("pipe")) {
    s->expect_keys({"radius", "axis_offset"});
    s->read("radius", c.pipe.radius);
    read_vector2(*s, "axis_offset", c.pipe.axis_offset);
  }
  if (const auto s = top.find("board")) {
    s->expect_keys({"side", "distances", "alphas_deg", "tilt_deg", "offset"});
    s->read("side", c.board.side);
    s->read("distances", c.board.distances);
    s->read("alphas_deg", c.board.alphas_deg);
    s->read("tilt_deg", c.board.tilt_deg);
    s->read("offset", c.board.offset);
  }
  if (const auto s = top.find("strips")) read_strips(*s, c.strips);
  if (const auto s = top.find("mirror")) {
    s->expect_keys({"center_offset", "radius", "tilt_deg", "angle_deg", "level"});
    read_vector2(*s, "center_offset", c.mirror.center_offset);
    s->read("radius", c.mirror.radius);
    s->read("tilt_deg", c.mirror.tilt_deg);
    s->read("angle_deg", c.mirror.angle_deg);
    s->read("level", c.mirror.level);
  }
}

// "exposure": the virtual camera's response and the scene's reflectivity (exposure_response.hpp).
void read_exposure(const ConfigNode& s, ExposureResponse& e) {
  s.expect_keys({"reference_us", "max_us", "max_gain_db", "stretches", "sectors"});
  s.read("reference_us", e.reference_us);
  s.read("max_us", e.max_us);
  s.read("max_gain_db", e.max_gain_db);
  // Each entry: [from, to) and the factor on the line there.
  const auto entries = [&s](std::string_view key, std::string_view from, std::string_view to) {
    std::vector<std::array<double, 3>> out;
    const auto list = s.find(key);
    if (!list) return out;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const ConfigNode item = (*list)[i];
      item.expect_keys({from, to, "factor"});
      std::array<double, 3> v{0, 0, 1};
      item.read(from, v[0]);
      item.read(to, v[1]);
      item.read("factor", v[2]);
      out.push_back(v);
    }
    return out;
  };
  if (s.has("stretches")) e.stretches.clear();
  for (const auto& v : entries("stretches", "from_x", "to_x")) e.stretches.push_back({v[0], v[1], v[2]});
  if (s.has("sectors")) e.sectors.clear();
  for (const auto& v : entries("sectors", "from_deg", "to_deg")) e.sectors.push_back({v[0], v[1], v[2]});
}

void read_sections(const ConfigNode& top, SimulationConfig& c) {
  top.expect_keys({"scene", "seed", "frames", "frame_rate", "sensor", "truth", "render", "drive",
                   "odometry_error", "corridor", "lcorridor", "pipe", "board", "strips", "mirror",
                   "exposure"});
  top.read("seed", c.seed);
  top.read("frames", c.frames);
  top.read("frame_rate", c.frame_rate);
  if (const auto sensor = top.find("sensor")) read_sensor(*sensor, c);
  if (const auto truth = top.find("truth")) read_truth(*truth, c.truth);
  if (const auto render = top.find("render")) read_render(*render, c.render);
  if (const auto drive = top.find("drive")) read_drive(*drive, c.drive);
  if (const auto e = top.find("odometry_error")) read_odometry_error(*e, c.odometry_error);
  read_scene_shapes(top, c);
  if (const auto exposure = top.find("exposure")) read_exposure(*exposure, c.exposure);
}

void apply_simulation_document(SimulationConfig& config, const json& doc, const std::string& source) {
  with_config_source(source, [&] {
    const ConfigNode top(doc, "");
    if (const auto scene = top.find("scene")) {
      const std::string name = scene->choice({simulation_scenes().begin(), simulation_scenes().end()});
      if (name != config.scene) config = default_simulation_config(name);
    }
    read_sections(top, config);
    validate(config);
  });
}

void require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) throw ConfigError(key, message);
}

void validate_odometry_error(const OdometryErrorSettings& e) {
  require(std::abs(e.scale) < 0.5, "odometry_error.scale", "must be within +-0.5");
  require(std::isfinite(e.heading_bias_deg_per_m) && std::abs(e.heading_bias_deg_per_m) < 90,
          "odometry_error.heading_bias_deg_per_m", "must be within +-90");
  require(e.heading_walk_deg >= 0, "odometry_error.heading_walk_deg", "must be >= 0");
  require(e.jitter_position >= 0 && e.jitter_position < 1, "odometry_error.jitter_position",
          "must be between 0 and 1 m");
  require(e.jitter_rotation_deg >= 0 && e.jitter_rotation_deg < 30, "odometry_error.jitter_rotation_deg",
          "must be between 0 and 30 degrees");
  require(e.slip_rate >= 0, "odometry_error.slip_rate", "must be >= 0");
  require(e.slip_length >= 0 && e.slip_length < 1, "odometry_error.slip_length", "must be between 0 and 1 m");
}

void validate_conditions(const FieldConditions& f) {
  require(f.speckle.contrast >= 0 && f.speckle.contrast <= 1, "render.speckle.contrast",
          "must be between 0 and 1");
  require(f.speckle.correlation >= 0.5, "render.speckle.correlation", "must be >= 0.5 pixels");
  const auto& a = f.ambient_light;
  require(a.gradient >= 0 && a.lamp_level >= 0, "render.ambient_light.gradient", "levels must be >= 0");
  require(a.lamp_radius > 0 && a.lamp_edge >= 0, "render.ambient_light.lamp_radius", "must be > 0 pixels");
  require(a.lamp_spacing > 0, "render.ambient_light.lamp_spacing", "must be > 0 metres");
  const auto& r = f.reflections;
  require(r.ghost_level >= 0 && r.ghost_level <= 4, "render.reflections.ghost_level",
          "must be between 0 and 4");
  require(std::abs(r.ghost_offset) >= 1, "render.reflections.ghost_offset",
          "must be at least 1 pixel either way");
  require(r.ghost_end_deg > r.ghost_start_deg, "render.reflections.ghost_end_deg",
          "must exceed ghost_start_deg");
  require(r.glints >= 0 && r.glints <= 10000, "render.reflections.glints", "must be between 0 and 10000");
  require(r.glint_level >= 0, "render.reflections.glint_level", "must be >= 0");
  const auto& s = f.reflectivity;
  require(s.dark >= 0 && s.bright >= 0, "render.reflectivity.dark", "factors must be >= 0");
  require(s.period > 0 && s.length >= 0 && 2 * s.length <= s.period, "render.reflectivity.length",
          "stretches must be >= 0 and fit twice in the period");
  require(f.motion_blur >= 0 && f.motion_blur <= 50, "render.motion_blur", "must be between 0 and 50 pixels");
  const auto& d = f.defects;
  require(d.hot_fraction >= 0 && d.dead_fraction >= 0 && d.hot_fraction + d.dead_fraction <= 0.01,
          "render.defects.hot_fraction", "fractions must be >= 0 and at most 1 % together");
}

}  // namespace

const std::vector<std::string>& simulation_scenes() {
  static const std::vector<std::string> names{"corridor", "lcorridor", "pipe", "board", "strips", "mirror"};
  return names;
}

SimulationConfig default_simulation_config(const std::string& scene) {
  const auto& names = simulation_scenes();
  if (std::find(names.begin(), names.end(), scene) == names.end()) {
    throw ConfigError(
        "scene", "unknown scene '" + scene + "' (known: corridor, lcorridor, pipe, board, strips, mirror)");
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

void apply_simulation_json(SimulationConfig& config, const std::string& json_text,
                           const std::string& source) {
  apply_simulation_document(config, parse_config_document(json_text, source, "scene file"), source);
}

void apply_simulation_file(SimulationConfig& config, const std::string& json_path) {
  apply_simulation_document(config, load_config_document(json_path, "scene file"), json_path);
}

SimulationConfig load_simulation_config(const std::string& scene, const std::string& json_path) {
  SimulationConfig config = default_simulation_config(scene);
  apply_simulation_file(config, json_path);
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
  require(r.bit_depth == 8 || r.bit_depth == 12 || r.bit_depth == 16, "render.bit_depth",
          "must be 8, 12 or 16");
  require(r.line_sigma >= 0.3 && r.line_sigma <= 50, "render.line_sigma",
          "must be between 0.3 and 50 pixels");
  require(r.line_peak >= 0, "render.line_peak", "must be >= 0");
  require(r.ambient >= 0 && r.outside_level >= 0 && r.lens_level >= 0, "render.ambient",
          "grey levels must be >= 0");
  require(r.read_noise >= 0, "render.read_noise", "must be >= 0");
  require(r.lens_radius >= 0, "render.lens_radius", "must be >= 0");
  require(r.rim_radius >= 0, "render.rim_radius", "must be >= 0");
  require(r.edge_blur >= 0, "render.edge_blur", "must be >= 0");
  require(r.defocus_rate >= 0 && r.defocus_rate <= 1, "render.defocus_rate", "must be between 0 and 1");
  require(r.focus_radius >= 0, "render.focus_radius", "must be >= 0");
  validate_conditions(r.conditions);
  const auto& d = c.drive;
  require(d.speed > 0, "drive.speed", "must be > 0");
  require(d.frame_spacing > 0, "drive.frame_spacing", "must be > 0");
  require(d.wander_wavelength > 0, "drive.wander_wavelength", "must be > 0");
  require(std::abs(d.wander_amplitude) < d.wander_wavelength / 8, "drive.wander_amplitude",
          "must be well below the wavelength");
  require(d.odometry_rate > 0, "drive.odometry_rate", "must be > 0");
  require(c.corridor.width > 0.2 && c.corridor.height > 0.2, "corridor.width",
          "corridor must be at least 0.2 m");
  require(d.sensor_height > 0 && d.sensor_height < c.corridor.height, "drive.sensor_height",
          "must lie between floor and ceiling");
  const auto& lc = c.lcorridor;
  require(lc.width > 0.5 && lc.height > 0.5, "lcorridor.width", "the L corridor must be at least 0.5 m");
  require(lc.turn_radius > 0.1 && lc.turn_radius < lc.width, "lcorridor.turn_radius",
          "must be between 0.1 m and the corridor's width");
  require(lc.first_leg > lc.turn_radius && lc.second_leg > lc.turn_radius, "lcorridor.first_leg",
          "both legs must be longer than the turn radius");
  require(lc.pillar_spacing >= 0, "lcorridor.pillar_spacing", "must be >= 0");
  require(lc.pillar_width > 0 && lc.pillar_depth > 0 && lc.pillar_depth < lc.width / 4,
          "lcorridor.pillar_depth",
          "pillars must be > 0 and stand off the wall by less than a quarter of the width");
  if (c.scene == "lcorridor") {
    require(d.sensor_height > 0 && d.sensor_height < lc.height, "drive.sensor_height",
            "must lie between floor and ceiling");
  }
  validate_odometry_error(c.odometry_error);
  require(c.pipe.radius > 0.1, "pipe.radius", "must be > 0.1 m");
  require(c.pipe.axis_offset.norm() < c.pipe.radius / 2, "pipe.axis_offset",
          "must be less than half the radius");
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
  for (const auto& l : c.strips.laths)
    require(l.distance > 0.1, "strips.laths", "distances must exceed 0.1 m");
  require(c.strips.positions >= 1, "strips.positions", "must be >= 1");
  const auto& e = c.exposure;
  require(e.reference_us > 0 && e.max_us >= e.reference_us / 1000, "exposure.reference_us",
          "must be > 0, with exposure.max_us not below a thousandth of it");
  require(e.max_gain_db >= 0, "exposure.max_gain_db", "must be >= 0");
  for (const auto& st : e.stretches) {
    require(st.to_x > st.from_x && st.factor >= 0, "exposure.stretches",
            "each needs from_x < to_x and factor >= 0");
  }
  for (const auto& se : e.sectors) {
    require(se.to_deg > se.from_deg && se.to_deg - se.from_deg <= 360 && se.factor >= 0, "exposure.sectors",
            "each needs from_deg < to_deg (at most 360 apart) and factor >= 0");
  }
  require(c.strips.step >= 0, "strips.step", "must be >= 0");
  require(c.mirror.radius > 10, "mirror.radius", "must be > 10 pixels");
  require(c.mirror.tilt_deg >= 0 && c.mirror.tilt_deg < 60, "mirror.tilt_deg", "must be in [0, 60) degrees");
  require(c.mirror.level >= 0, "mirror.level", "must be >= 0");
}

int simulation_frame_count(const SimulationConfig& c) {
  if (c.frames > 0) return c.frames;
  if (c.scene == "corridor") return 400;
  if (c.scene == "pipe") return 200;
  if (c.scene == "lcorridor") {
    const auto& l = c.lcorridor;
    const double length = l.first_leg + l.second_leg + (std::numbers::pi / 2 - 2) * l.turn_radius;
    return static_cast<int>(length / c.drive.frame_spacing) + 1;
  }
  if (c.scene == "board") return static_cast<int>(c.board.distances.size() * c.board.alphas_deg.size());
  if (c.scene == "strips") return 2 * c.strips.positions;
  return 5;  // mirror
}

}  // namespace omniprof
