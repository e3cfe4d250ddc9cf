// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/sim/scene_truth.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "config_document.hpp"
#include "config_reader.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "omniprof/io/sensor_file.hpp"
#include "sensor_document.hpp"
#include "truth_document.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "omniprof-truth/1";
constexpr double kDeg = 180.0 / std::numbers::pi;

const char* kind_name(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::Rectangle:
      return "rectangle";
    case SurfaceKind::Box:
      return "box";
    case SurfaceKind::Cylinder:
      return "cylinder";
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
  return {{"phi_deg", e.phi * kDeg},
          {"range", e.range},
          {"pixel", vec2(e.pixel)},
          {"world", vec3(e.world)},
          {"free", e.free}};
}

// --- reading: the config reader names the full key of what is wrong ---

template <int N>
Eigen::Matrix<double, N, 1> vector(const ConfigNode& node) {
  const auto a = node.numbers_of<N>();
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = a[static_cast<std::size_t>(i)];
  return v;
}

Eigen::Isometry3d read_pose(const ConfigNode& node) {
  const Eigen::Vector3d t = vector<3>(node.at("translation"));
  const Eigen::Vector4d q = vector<4>(node.at("rotation"));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  pose.translation() = t;
  return pose;
}

SegmentEnd read_end(const ConfigNode& node) {
  node.expect_keys({"phi_deg", "range", "pixel", "world", "free"});
  SegmentEnd e;
  e.phi = node.at("phi_deg").number() / kDeg;
  e.range = node.at("range").number();
  e.pixel = vector<2>(node.at("pixel"));
  e.world = vector<3>(node.at("world"));
  e.free = node.at("free").boolean();
  return e;
}

Scene read_scene(const ConfigNode& node) {
  node.expect_keys({"surfaces"});
  const ConfigNode surfaces = node.at("surfaces");
  Scene scene;
  for (std::size_t j = 0; j < surfaces.size(); ++j) {
    const ConfigNode s = surfaces[j];
    s.expect_keys({"name", "kind", "translation", "rotation", "size"});
    Surface surface;
    const std::string kind = s.at("kind").choice({"rectangle", "box", "cylinder"});
    surface.kind = kind == "box"        ? SurfaceKind::Box
                   : kind == "cylinder" ? SurfaceKind::Cylinder
                                        : SurfaceKind::Rectangle;
    s.read("name", surface.name);
    surface.pose = read_pose(s);
    surface.size = vector<3>(s.at("size"));
    scene.add(surface);
  }
  return scene;
}

std::vector<LineSegment> read_segments(const ConfigNode& segments) {
  std::vector<LineSegment> out;
  for (std::size_t j = 0; j < segments.size(); ++j) {
    const ConfigNode s = segments[j];
    s.expect_keys({"surface", "face", "length", "start", "end"});
    LineSegment segment;
    segment.surface = static_cast<int>(s.at("surface").integer({0, std::numeric_limits<int>::max()}));
    segment.face = static_cast<int>(s.at("face").integer({0, std::numeric_limits<int>::max()}));
    segment.start = read_end(s.at("start"));
    segment.end = read_end(s.at("end"));
    out.push_back(segment);
  }
  return out;
}

FrameTruth read_frame(const ConfigNode& node, std::size_t scene_count) {
  node.expect_keys({"index", "timestamp_ns", "scene", "base_pose", "sensor_pose", "rays_in_fan",
                    "rays_visible", "segments", "board"});
  FrameTruth f;
  f.index =
      static_cast<std::uint64_t>(node.at("index").integer({0, std::numeric_limits<std::int64_t>::max()}));
  f.timestamp_ns =
      node.at("timestamp_ns")
          .integer({std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max()});
  f.scene =
      static_cast<std::size_t>(node.at("scene").integer({0, static_cast<std::int64_t>(scene_count) - 1}));
  f.base_pose = read_pose(node.at("base_pose"));
  f.sensor_pose = read_pose(node.at("sensor_pose"));
  if (const auto in_fan = node.find("rays_in_fan")) {
    f.rays_in_fan = static_cast<int>(in_fan->integer({0, std::numeric_limits<int>::max()}));
    f.rays_visible = static_cast<int>(node.at("rays_visible").integer({0, std::numeric_limits<int>::max()}));
  }
  if (const auto segments = node.find("segments")) f.segments = read_segments(*segments);
  return f;
}

Ellipse read_mirror_ellipse(const ConfigNode& node) {
  node.expect_keys({"center", "axes", "semi_axes", "angle_deg", "eccentricity"});
  Ellipse e;
  e.center = vector<2>(node.at("center"));
  const Eigen::Vector2d axes = vector<2>(node.at("axes"));  // full lengths; the rest is derived
  e.major = axes.x();
  e.minor = axes.y();
  e.angle_deg = node.at("angle_deg").number();
  return e;
}

// The field conditions as rendered; the secondary reflection is labelled as not the line
// (ray_truth's ghost_radius).
json conditions_json(const FieldConditions& f) {
  const auto& a = f.ambient_light;
  const auto& g = f.reflections;
  return json{
      {"speckle", {{"contrast", f.speckle.contrast}, {"correlation", f.speckle.correlation}}},
      {"ambient_light",
       {{"gradient", a.gradient},
        {"gradient_angle_deg", a.gradient_angle_deg},
        {"lamp_level", a.lamp_level},
        {"lamp_radius", a.lamp_radius},
        {"lamp_edge", a.lamp_edge},
        {"lamp_spacing", a.lamp_spacing},
        {"lamp_phi_deg", a.lamp_phi_deg}}},
      {"reflections",
       {{"ghost_level", g.ghost_level},
        {"ghost_offset", g.ghost_offset},
        {"ghost_start_deg", g.ghost_start_deg},
        {"ghost_end_deg", g.ghost_end_deg},
        {"glints", g.glints},
        {"glint_level", g.glint_level},
        {"ghost_is_line", false}}},
      {"reflectivity",
       {{"dark", f.reflectivity.dark},
        {"bright", f.reflectivity.bright},
        {"period", f.reflectivity.period},
        {"length", f.reflectivity.length}}},
      {"motion_blur", f.motion_blur},
      {"defects", {{"hot_fraction", f.defects.hot_fraction}, {"dead_fraction", f.defects.dead_fraction}}}};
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
      f["board"] = {{"side", c.board.side},
                    {"distance", c.board.distances[i % nd]},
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
       {{"line_sigma", r.line_sigma},
        {"line_peak", r.line_peak},
        {"ambient", r.ambient},
        {"outside_level", r.outside_level},
        {"read_noise", r.read_noise},
        {"lens_radius", r.lens_radius},
        {"lens_level", r.lens_level},
        {"rim_radius", r.rim_radius},
        {"edge_blur", r.edge_blur},
        {"focus_radius", r.focus_radius},
        {"defocus_rate", r.defocus_rate},
        {"occlusion", r.occlusion},
        {"levels", "8-bit scale"},
        {"conditions", conditions_json(r.conditions)}}},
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

// A truth file is data the simulator wrote: a bad one is a FormatError, still naming the key.
struct SceneTruthReader {
  static SceneTruth read(const nlohmann::json& doc, const std::string& source);
};

SceneTruth SceneTruthReader::read(const nlohmann::json& doc, const std::string& source) {
  try {
    const ConfigNode root(doc, "");
    root.expect_keys({"format", "scene", "seed", "frame_count", "bit_depth", "sensor", "nominal_sensor",
                      "render", "scenes", "frames", "mirror"});
    if (root.at("format").string() != kFormat) root.at("format").fail(std::string("is not ") + kFormat);
    SceneTruth t;
    t.type_ = root.at("scene").string();
    t.sensor_ = read_sensor_config(root.at("sensor"));
    t.nominal_ = read_sensor_config(root.at("nominal_sensor"));
    const ConfigNode scenes = root.at("scenes");
    for (std::size_t i = 0; i < scenes.size(); ++i) t.scenes_.push_back(read_scene(scenes[i]));
    const ConfigNode frames = root.at("frames");
    for (std::size_t i = 0; i < frames.size(); ++i)
      t.frames_.push_back(read_frame(frames[i], t.scenes_.size()));
    if (const auto mirror = root.find("mirror")) t.mirror_ = read_mirror_ellipse(*mirror);
    return t;
  } catch (const ConfigError& e) {
    throw FormatError(source + ": " + e.what());
  }
}

SceneTruth SceneTruth::load(const std::filesystem::path& path) {
  return SceneTruthReader::read(load_config_document(path, "truth file"), path.string());
}

SceneTruth SceneTruth::parse(const std::string& text, const std::string& source) {
  return SceneTruthReader::read(parse_config_document(text, source, "truth file"), source);
}

double SceneTruth::distance(const Eigen::Vector3d& world) const {
  if (scenes_.empty()) return std::numeric_limits<double>::infinity();
  return scenes_.front().distance(world);
}

double SceneTruth::distance(const Eigen::Vector3d& world, std::size_t index) const {
  if (index >= frames_.size())
    throw ConfigError("frame", "frame " + std::to_string(index) + " is not in the truth");
  return scenes_[frames_[index].scene].distance(world);
}

}  // namespace omniprof
