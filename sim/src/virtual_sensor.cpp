// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/sim/virtual_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "frame_renderer.hpp"
#include "laser_profile.hpp"
#include "odometry_error.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "scene_library.hpp"
#include "truth_document.hpp"

namespace omniprof {

namespace {

constexpr std::int64_t kFirstFrameNs = 1'000'000'000;  // room for odometry before the first frame

double frame_rate_of(const SimulationConfig& c, bool moving) {
  if (c.frame_rate > 0) return c.frame_rate;
  return moving ? c.drive.speed / c.drive.frame_spacing : 25.0;
}

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 31)) * 0xBF58476D1CE4E5B9ULL;
  return z ^ (z >> 29);
}

}  // namespace

struct VirtualSensor::Impl {
  SimulationConfig config;
  SensorConfig nominal;
  SensorConfig truth;
  std::size_t frames = 0;
  bool moving = false;
  double rate = 25;
  std::vector<Scene> scenes;
  std::vector<std::size_t> frame_scene;
  Ellipse rim;
  bool has_laser = true;
  std::unique_ptr<SensorModel> model;
  std::unique_ptr<sim::LaserProfile> profile;
  std::unique_ptr<sim::FrameRenderer> renderer;
  ExposureSetting exposure;

  double seconds(std::size_t k) const { return static_cast<double>(k) / rate; }
  Eigen::Isometry3d base(std::size_t k) const {
    return moving ? sim::path_pose(config, seconds(k)) : Eigen::Isometry3d::Identity();
  }
  Eigen::Isometry3d world_sensor(std::size_t k) const { return base(k) * truth.mount; }
  void check(std::size_t k) const {
    if (k >= frames) {
      throw ConfigError("frame", "frame " + std::to_string(k) + " is beyond the simulation's " +
                                     std::to_string(frames) + " frames");
    }
  }
  // Metres travelled at frame k (lamps and reflectivity stretches pass with it); static
  // scenes step 1 cm a frame so their frames differ too.
  double drive_x(std::size_t k) const {
    if (!moving) return 0.01 * static_cast<double>(k);
    return (world_sensor(k) * Eigen::Vector3d(0, 0, -truth.baseline)).x();
  }
  const sim::LaserProfile& trace(std::size_t k) {
    profile->trace(scenes[frame_scene[k]], world_sensor(k), config.render.occlusion);
    return *profile;
  }
};

VirtualSensor::VirtualSensor(SimulationConfig config) : impl_(std::make_unique<Impl>()) {
  validate(config);
  Impl& m = *impl_;
  m.config = std::move(config);
  const SimulationConfig& c = m.config;
  m.frames = static_cast<std::size_t>(simulation_frame_count(c));
  m.moving = c.scene == "corridor" || c.scene == "lcorridor" || c.scene == "pipe";
  m.has_laser = c.scene != "mirror";
  m.rate = frame_rate_of(c, m.moving);
  m.exposure = {std::min(c.exposure.reference_us, 1e6 / m.rate), 0.0};
  m.nominal = c.sensor;
  m.truth = c.truth;
  const double scale = ((1 << c.render.bit_depth) - 1) / 255.0;
  m.nominal.extraction.threshold = c.sensor.extraction.threshold * scale;
  m.truth.extraction.threshold = m.nominal.extraction.threshold;
  m.nominal.camera.bit_depth = c.render.bit_depth;
  m.truth.camera.bit_depth = c.render.bit_depth;
  if (m.moving) {
    m.nominal.mount = sim::drive_mount(c.drive);
    m.truth.mount = m.nominal.mount;
  }
  m.model = std::make_unique<SensorModel>(m.truth);

  const double rim_radius = c.render.rim_radius > 0 ? c.render.rim_radius : m.truth.extraction.r_max;
  m.rim = {m.truth.center, 2 * rim_radius, 2 * rim_radius, 0.0};
  double inside = c.render.ambient;
  SensorConfig render_truth = m.truth;
  if (c.scene == "mirror") {
    const double tilt = c.mirror.tilt_deg * std::numbers::pi / 180.0;
    m.rim.center = m.truth.center + c.mirror.center_offset;
    m.rim.major = 2 * c.mirror.radius;
    m.rim.minor = 2 * c.mirror.radius * std::cos(tilt);
    m.rim.angle_deg = c.mirror.angle_deg;
    inside = c.mirror.level;
    render_truth.center = m.rim.center;  // the lens reflection sits at the mirror's centre
  }

  m.frame_scene.assign(m.frames, 0);
  if (c.scene == "corridor" || c.scene == "pipe") {
    // The laser plane's x at the first frame, and how far it travels.
    const double scan_x =
        (sim::drive_pose(c.drive, 0.0) * m.truth.mount * Eigen::Vector3d(0, 0, -m.truth.baseline)).x();
    const double length = c.drive.speed * m.seconds(m.frames - 1);
    m.scenes.push_back(c.scene == "corridor" ? sim::corridor_scene(c, scan_x, length)
                                             : sim::pipe_scene(c, scan_x, length));
  } else if (c.scene == "lcorridor") {
    m.scenes.push_back(sim::lcorridor_scene(c));
  } else if (c.scene == "board") {
    const std::size_t nd = c.board.distances.size();
    for (const double alpha : c.board.alphas_deg) {
      for (const double d : c.board.distances) m.scenes.push_back(sim::board_scene(c, d, alpha));
    }
    for (std::size_t k = 0; k < m.frames; ++k) m.frame_scene[k] = k % (nd * c.board.alphas_deg.size());
  } else if (c.scene == "strips") {
    for (int p = 0; p < c.strips.positions; ++p) m.scenes.push_back(sim::strips_scene(c, p * c.strips.step));
    for (std::size_t k = 0; k < m.frames; ++k)
      m.frame_scene[k] = k % static_cast<std::size_t>(c.strips.positions);
  } else {
    m.scenes.emplace_back();
  }
  // Static scenes are built in the sensor frame; the world is the base frame.
  if (!m.moving && m.has_laser) {
    for (auto& scene : m.scenes) {
      std::vector<Surface> surfaces = scene.surfaces();
      for (auto& s : surfaces) s.pose = m.truth.mount * s.pose;
      scene = Scene(std::move(surfaces));
    }
  }
  m.profile = std::make_unique<sim::LaserProfile>(*m.model, rim_radius);
  m.renderer = std::make_unique<sim::FrameRenderer>(render_truth, c.render, m.rim, inside, c.seed);
}

VirtualSensor::~VirtualSensor() = default;
VirtualSensor::VirtualSensor(VirtualSensor&&) noexcept = default;
VirtualSensor& VirtualSensor::operator=(VirtualSensor&&) noexcept = default;

const SimulationConfig& VirtualSensor::config() const { return impl_->config; }
const SensorConfig& VirtualSensor::sensor() const { return impl_->nominal; }
const SensorConfig& VirtualSensor::true_sensor() const { return impl_->truth; }
std::size_t VirtualSensor::frame_count() const { return impl_->frames; }
bool VirtualSensor::moving() const { return impl_->moving; }
int VirtualSensor::bit_depth() const { return impl_->config.render.bit_depth; }
PixelFormat VirtualSensor::pixel_format() const {
  return bit_depth() == 8 ? PixelFormat::Mono8 : PixelFormat::Mono16;
}
std::size_t VirtualSensor::frame_bytes() const {
  return static_cast<std::size_t>(impl_->truth.camera.width) *
         static_cast<std::size_t>(impl_->truth.camera.height) * (bit_depth() == 8 ? 1U : 2U);
}

FrameInfo VirtualSensor::frame_info(std::size_t index) const {
  impl_->check(index);
  FrameInfo info;
  info.index = index;
  info.device_timestamp_ns =
      kFirstFrameNs + static_cast<std::int64_t>(std::llround(impl_->seconds(index) * 1e9));
  info.host_timestamp_ns = info.device_timestamp_ns;
  return info;
}

Eigen::Isometry3d VirtualSensor::base_pose(std::size_t index) const {
  impl_->check(index);
  return impl_->base(index);
}

Eigen::Isometry3d VirtualSensor::sensor_pose(std::size_t index) const {
  impl_->check(index);
  return impl_->world_sensor(index);
}

const Scene& VirtualSensor::scene(std::size_t index) const {
  impl_->check(index);
  return impl_->scenes[impl_->frame_scene[index]];
}

std::size_t VirtualSensor::scene_count() const { return impl_->scenes.size(); }

std::size_t VirtualSensor::scene_index(std::size_t index) const {
  impl_->check(index);
  return impl_->frame_scene[index];
}

std::vector<PoseSample> VirtualSensor::odometry() const {
  std::vector<PoseSample> samples;
  if (!impl_->moving) return samples;
  const Impl& m = *impl_;
  // Sampled on its own clock, not at the frames, so readers must interpolate.
  const double period = 1.0 / m.config.drive.odometry_rate;
  const double first = -0.1;
  const double last = m.seconds(m.frames - 1) + 0.1;
  for (double t = first; t <= last + period; t += period) {
    samples.push_back(sim::pose_sample(kFirstFrameNs + static_cast<std::int64_t>(std::llround(t * 1e9)),
                                       sim::path_pose(m.config, t)));
  }
  return sim::corrupt_odometry(samples, m.config.odometry_error);
}

std::vector<PoseSample> VirtualSensor::true_trajectory() const {
  std::vector<PoseSample> samples;
  if (!impl_->moving) return samples;
  for (std::size_t k = 0; k < impl_->frames; ++k) {
    samples.push_back(sim::pose_sample(frame_info(k).device_timestamp_ns, impl_->base(k)));
  }
  return samples;
}

std::vector<RayTruth> VirtualSensor::ray_truth(std::size_t index) const {
  impl_->check(index);
  Impl& m = *impl_;
  const int n = m.truth.extraction.rays;
  std::vector<RayTruth> out(static_cast<std::size_t>(n));
  if (!m.has_laser) return out;
  const auto& profile = m.trace(index);
  const double two_pi = 2.0 * std::numbers::pi;
  for (int i = 0; i < n; ++i) {
    const double phi = m.model->ray_angle(i);
    if (!m.model->in_fan(phi)) continue;
    double psi = phi - profile.fan_start();
    psi -= two_pi * std::floor(psi / two_pi);
    psi = std::min(psi, profile.fan_width());
    const auto hit = profile.cast(psi);
    if (!hit) continue;
    RayTruth& t = out[static_cast<std::size_t>(i)];
    t.hit = true;
    t.range = hit->t;
    t.radius = m.model->pixel_radius_from_range(hit->t);
    t.surface = hit->surface;
    const double ghost = m.config.render.conditions.reflections.ghost_level * m.renderer->ghost_weight(phi);
    if (ghost > 0) t.ghost_radius = t.radius + m.config.render.conditions.reflections.ghost_offset;
  }
  return out;
}

std::vector<LineSegment> VirtualSensor::segments(std::size_t index) const {
  impl_->check(index);
  Impl& m = *impl_;
  std::vector<LineSegment> out;
  if (!m.has_laser) return out;
  const auto& profile = m.trace(index);
  const Scene& scene = m.scenes[m.frame_scene[index]];
  const auto end_at = [&](const sim::LinePiece& piece, double psi, bool free) {
    const Ray ray = profile.ray(psi);
    SegmentEnd e;
    e.phi = profile.fan_start() + psi;
    e.free = free;
    e.range = scene.intersect_face(ray, piece.surface, piece.face).value_or(0.0);
    e.world = ray.origin + e.range * ray.direction;
    const double r = m.model->pixel_radius_from_range(e.range);
    e.pixel = m.truth.center + r * Eigen::Vector2d(std::cos(e.phi), std::sin(e.phi));
    return e;
  };
  for (const auto& piece : profile.pieces()) {
    LineSegment seg;
    seg.surface = piece.surface;
    seg.face = piece.face;
    seg.start = end_at(piece, piece.psi0, piece.free0);
    seg.end = end_at(piece, piece.psi1, piece.free1);
    out.push_back(seg);
  }
  return out;
}

std::optional<Ellipse> VirtualSensor::mirror_ellipse() const {
  if (impl_->config.scene != "mirror") return std::nullopt;
  return impl_->rim;
}

FrameView VirtualSensor::render(std::size_t index, std::uint8_t* data, std::ptrdiff_t stride) {
  impl_->check(index);
  Impl& m = *impl_;
  const int bpp = bit_depth() == 8 ? 1 : 2;
  if (data == nullptr || stride < static_cast<std::ptrdiff_t>(m.truth.camera.width) * bpp) {
    throw ConfigError("frame", "render target is null or its stride is shorter than a row");
  }
  const sim::LaserProfile* profile = m.has_laser ? &m.trace(index) : nullptr;
  const ExposureResponse& response = m.config.exposure;
  const double scale = exposure_scale(response, m.exposure);
  sim::Photometry photometry;
  photometry.line =
      static_cast<float>(scale * stretch_factor(response, m.world_sensor(index).translation().x()));
  photometry.background = static_cast<float>(scale);
  photometry.noise = static_cast<float>(std::pow(10.0, m.exposure.gain_db / 20.0));
  photometry.sectors = response.sectors.empty() ? nullptr : &response;
  m.renderer->set_photometry(photometry);
  m.renderer->render(profile, mix(m.config.seed, index), m.drive_x(index), data, stride);
  FrameView view;
  view.data = data;
  view.width = m.truth.camera.width;
  view.height = m.truth.camera.height;
  view.stride = stride;
  view.format = pixel_format();
  view.bit_depth = bit_depth();
  return view;
}

ExposureSetting VirtualSensor::set_exposure(const ExposureSetting& setting) {
  const ExposureLimits l = exposure_limits();
  impl_->exposure = {std::clamp(setting.exposure_us, l.min_us, l.max_us),
                     std::clamp(setting.gain_db, l.min_gain_db, l.max_gain_db)};
  return impl_->exposure;
}

ExposureSetting VirtualSensor::exposure() const { return impl_->exposure; }

ExposureLimits VirtualSensor::exposure_limits() const {
  const ExposureResponse& r = impl_->config.exposure;
  return {1.0, std::min(r.max_us, 1e6 / impl_->rate), 0.0, r.max_gain_db};  // no longer than a frame
}

std::string VirtualSensor::truth_json() const { return sim::truth_document(*this); }

}  // namespace omniprof
