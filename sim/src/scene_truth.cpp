#include "omniprof/io/sensor_file.hpp"
#include "omniprof/sim/scene_truth.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "omniprof/io/atomic_file.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "truth_document.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "omniprof-truth/1";
constexpr double kDeg = 180.0 / std::numbers::pi;

const char* kind_name(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::Rectangle: return "rectangle";
    case SurfaceKind::Box: return "box";
    case SurfaceKind::Cylinder: return "cylinder";
  }
  return "rectangle";
}

json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json vec2(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

json pose_json(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  return {{"translation", vec3(pose.translation())}, {"rotation", {q.w(), q.x(), q.y(), q.z()}}};
}

json end_json(const SegmentEnd& e) {
  return {{"phi_deg", e.phi * kDeg}, {"range", e.range}, {"pixel", vec2(e.pixel)}, {"world", vec3(e.world)},
          {"free", e.free}};
}

// --- reading: every accessor names the path of what is wrong ---

const json& at(const json& node, const std::string& key, const std::string& where) {
  if (!node.is_object() || !node.contains(key)) throw FormatError(where + ": missing key '" + key + "'");
  return node.at(key);
}

double number(const json& node, const std::string& where) {
  if (!node.is_number()) throw FormatError(where + ": expected a number");
  return node.get<double>();
}

template <int N>
Eigen::Matrix<double, N, 1> vector(const json& node, const std::string& where) {
  if (!node.is_array() || node.size() != N) {
    throw FormatError(where + ": expected an array of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = number(node[static_cast<std::size_t>(i)], where);
  return v;
}

Eigen::Isometry3d read_pose(const json& node, const std::string& where) {
  const Eigen::Vector3d t = vector<3>(at(node, "translation", where), where + ".translation");
  const Eigen::Vector4d q = vector<4>(at(node, "rotation", where), where + ".rotation");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  pose.translation() = t;
  return pose;
}

SegmentEnd read_end(const json& node, const std::string& where) {
  SegmentEnd e;
  e.phi = number(at(node, "phi_deg", where), where + ".phi_deg") / kDeg;
  e.range = number(at(node, "range", where), where + ".range");
  e.pixel = vector<2>(at(node, "pixel", where), where + ".pixel");
  e.world = vector<3>(at(node, "world", where), where + ".world");
  const json& f = at(node, "free", where);
  if (!f.is_boolean()) throw FormatError(where + ".free: expected true or false");
  e.free = f.get<bool>();
  return e;
}

}  // namespace

namespace sim {

std::string truth_document(const VirtualSensor& sensor) {
  const SimulationConfig& c = sensor.config();
  json scenes = json::array();
  for (std::size_t s = 0; s < sensor.scene_count(); ++s) {
    // scene() is per frame; find a frame showing scene s.
    std::size_t frame = 0;
    while (frame < sensor.frame_count() && sensor.scene_index(frame) != s) ++frame;
    json surfaces = json::array();
    if (frame < sensor.frame_count()) {
      for (const Surface& surface : sensor.scene(frame).surfaces()) {
        const Eigen::Quaterniond q(surface.pose.linear());
        surfaces.push_back({{"name", surface.name},
                            {"kind", kind_name(surface.kind)},
                            {"translation", vec3(surface.pose.translation())},
                            {"rotation", {q.w(), q.x(), q.y(), q.z()}},
                            {"size", vec3(surface.size)}});
      }
    }
    scenes.push_back({{"surfaces", surfaces}});
  }
  json frames = json::array();
  const bool with_segments = !sensor.moving() && c.scene != "mirror";
  for (std::size_t k = 0; k < sensor.frame_count(); ++k) {
    const FrameInfo info = sensor.frame_info(k);
    json f = {{"index", info.index},
              {"timestamp_ns", info.device_timestamp_ns},
              {"scene", sensor.scene_index(k)},
              {"base_pose", pose_json(sensor.base_pose(k))},
              {"sensor_pose", pose_json(sensor.sensor_pose(k))}};
    if (c.scene != "mirror") {
      // In-fan rays whose laser point the camera sees (objects can hide some from the mirror).
      const SensorModel model(sensor.true_sensor());
      int in_fan = 0;
      int visible = 0;
      const auto rays = sensor.ray_truth(k);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        in_fan += model.in_fan(model.ray_angle(static_cast<int>(i)));
        visible += rays[i].hit;
      }
      f["rays_in_fan"] = in_fan;
      f["rays_visible"] = visible;
    }
    if (with_segments) {
      json segs = json::array();
      for (const LineSegment& s : sensor.segments(k)) {
        segs.push_back({{"surface", s.surface},
                        {"face", s.face},
                        {"length", s.length()},
                        {"start", end_json(s.start)},
                        {"end", end_json(s.end)}});
      }
      f["segments"] = segs;
    }
    if (c.scene == "board") {
      const std::size_t i = sensor.scene_index(k);
      const std::size_t nd = c.board.distances.size();
      f["board"] = {{"side", c.board.side}, {"distance", c.board.distances[i % nd]},
                    {"alpha_deg", c.board.alphas_deg[i / nd]}};
    }
    frames.push_back(f);
  }
  const auto& r = c.render;
  json doc = {
      {"format", kFormat},
      {"scene", c.scene},
      {"seed", c.seed},
      {"frame_count", sensor.frame_count()},
      {"bit_depth", r.bit_depth},
      {"sensor", json::parse(to_json(sensor.true_sensor()))},
      {"nominal_sensor", json::parse(to_json(sensor.sensor()))},
      {"render",
       {{"line_sigma", r.line_sigma}, {"line_peak", r.line_peak}, {"ambient", r.ambient},
        {"outside_level", r.outside_level}, {"read_noise", r.read_noise}, {"lens_radius", r.lens_radius},
        {"lens_level", r.lens_level}, {"rim_radius", r.rim_radius}, {"edge_blur", r.edge_blur},
        {"focus_radius", r.focus_radius}, {"defocus_rate", r.defocus_rate}, {"occlusion", r.occlusion},
        {"levels", "8-bit scale"}}},
      {"scenes", scenes},
      {"frames", frames},
  };
  if (const auto m = sensor.mirror_ellipse()) {
    doc["mirror"] = {{"center", vec2(m->center)},
                     {"axes", {m->major, m->minor}},
                     {"semi_axes", {m->major / 2, m->minor / 2}},
                     {"angle_deg", m->angle_deg},
                     {"eccentricity", m->eccentricity()}};
  }
  return doc.dump(1) + "\n";
}

}  // namespace sim

SceneTruth SceneTruth::load(const std::filesystem::path& path) { return parse(read_text_file(path), path.string()); }

SceneTruth SceneTruth::parse(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const std::exception& e) {
    throw FormatError(source + ": not valid JSON: " + e.what());
  }
  SceneTruth t;
  const json& format = at(doc, "format", source);
  if (!format.is_string() || format.get<std::string>() != kFormat) {
    throw FormatError(source + ": format is not " + std::string(kFormat));
  }
  const json& type = at(doc, "scene", source);
  if (!type.is_string()) throw FormatError(source + ": scene: expected a string");
  t.type_ = type.get<std::string>();
  try {
    t.sensor_ = parse_sensor_config(at(doc, "sensor", source).dump(), source + " (sensor)");
    t.nominal_ = parse_sensor_config(at(doc, "nominal_sensor", source).dump(), source + " (nominal_sensor)");
  } catch (const ConfigError& e) {
    throw FormatError(e.what());
  }
  const json& scenes = at(doc, "scenes", source);
  if (!scenes.is_array()) throw FormatError(source + ": scenes: expected an array");
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const std::string where = source + ": scenes[" + std::to_string(i) + "]";
    const json& surfaces = at(scenes[i], "surfaces", where);
    if (!surfaces.is_array()) throw FormatError(where + ".surfaces: expected an array");
    Scene scene;
    for (std::size_t j = 0; j < surfaces.size(); ++j) {
      const std::string w = where + ".surfaces[" + std::to_string(j) + "]";
      const json& node = surfaces[j];
      Surface s;
      const json& kind = at(node, "kind", w);
      const std::string k = kind.is_string() ? kind.get<std::string>() : "";
      if (k == "rectangle") {
        s.kind = SurfaceKind::Rectangle;
      } else if (k == "box") {
        s.kind = SurfaceKind::Box;
      } else if (k == "cylinder") {
        s.kind = SurfaceKind::Cylinder;
      } else {
        throw FormatError(w + ".kind: expected rectangle, box or cylinder");
      }
      if (node.contains("name") && node["name"].is_string()) s.name = node["name"].get<std::string>();
      s.pose = read_pose(node, w);
      s.size = vector<3>(at(node, "size", w), w + ".size");
      scene.add(s);
    }
    t.scenes_.push_back(std::move(scene));
  }
  const json& frames = at(doc, "frames", source);
  if (!frames.is_array()) throw FormatError(source + ": frames: expected an array");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string where = source + ": frames[" + std::to_string(i) + "]";
    const json& node = frames[i];
    FrameTruth f;
    f.index = static_cast<std::uint64_t>(number(at(node, "index", where), where + ".index"));
    f.timestamp_ns = at(node, "timestamp_ns", where).get<std::int64_t>();
    const double scene = number(at(node, "scene", where), where + ".scene");
    if (scene < 0 || scene >= static_cast<double>(t.scenes_.size())) throw FormatError(where + ".scene: out of range");
    f.scene = static_cast<std::size_t>(scene);
    f.base_pose = read_pose(at(node, "base_pose", where), where + ".base_pose");
    f.sensor_pose = read_pose(at(node, "sensor_pose", where), where + ".sensor_pose");
    if (node.contains("rays_in_fan")) {
      f.rays_in_fan = static_cast<int>(number(node["rays_in_fan"], where + ".rays_in_fan"));
      f.rays_visible = static_cast<int>(number(at(node, "rays_visible", where), where + ".rays_visible"));
    }
    if (node.contains("segments")) {
      const json& segs = node["segments"];
      for (std::size_t j = 0; j < segs.size(); ++j) {
        const std::string w = where + ".segments[" + std::to_string(j) + "]";
        LineSegment s;
        s.surface = static_cast<int>(number(at(segs[j], "surface", w), w + ".surface"));
        s.face = static_cast<int>(number(at(segs[j], "face", w), w + ".face"));
        s.start = read_end(at(segs[j], "start", w), w + ".start");
        s.end = read_end(at(segs[j], "end", w), w + ".end");
        f.segments.push_back(s);
      }
    }
    t.frames_.push_back(std::move(f));
  }
  if (doc.contains("mirror")) {
    const json& m = doc["mirror"];
    const std::string where = source + ": mirror";
    Ellipse e;
    e.center = vector<2>(at(m, "center", where), where + ".center");
    const Eigen::Vector2d axes = vector<2>(at(m, "axes", where), where + ".axes");
    e.major = axes.x();
    e.minor = axes.y();
    e.angle_deg = number(at(m, "angle_deg", where), where + ".angle_deg");
    t.mirror_ = e;
  }
  return t;
}

double SceneTruth::distance(const Eigen::Vector3d& world) const {
  if (scenes_.empty()) return std::numeric_limits<double>::infinity();
  return scenes_.front().distance(world);
}

double SceneTruth::distance(const Eigen::Vector3d& world, std::size_t index) const {
  if (index >= frames_.size()) throw ConfigError("frame", "frame " + std::to_string(index) + " is not in the truth");
  return scenes_[frames_[index].scene].distance(world);
}

}  // namespace omniprof
