// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "omniprof/io/sensor_file.hpp"
#include "omniprof/sim/scene_truth.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

using namespace omniprof;

namespace {

// open_source() knows the schemes a program registers.
const bool kSchemesRegistered = (register_sim_source(), true);

constexpr double kPi = std::numbers::pi;

// A noise-free 16-bit setup with the mirror centre on a pixel, so rows and
// diagonals through the centre are rays whose pixels have exactly the ray's angle.
SimulationConfig clean(const std::string& scene) {
  SimulationConfig c = default_simulation_config(scene);
  c.sensor.center = {1160, 864};
  c.truth.center = {1160, 864};
  c.render.read_noise = 0;
  c.render.bit_depth = 16;
  return c;
}

struct Image {
  std::vector<std::uint8_t> bytes;
  FrameView view;
};

Image render(VirtualSensor& sensor, std::size_t k) {
  Image img;
  const int bpp = sensor.bit_depth() == 8 ? 1 : 2;
  const std::ptrdiff_t stride = sensor.sensor().camera.width * bpp;
  img.bytes.resize(static_cast<std::size_t>(stride) * sensor.sensor().camera.height);
  img.view = sensor.render(k, img.bytes.data(), stride);
  return img;
}

// Vertex of the parabola through log-intensities at radii r_mid - step, r_mid, r_mid + step
// (exact for a Gaussian).
double log_parabola_peak(double r_mid, double step, double a, double b, double c) {
  const double la = std::log(a);
  const double lb = std::log(b);
  const double lc = std::log(c);
  return r_mid + step * 0.5 * (la - lc) / (la - 2 * lb + lc);
}

// The line's centre along a ray through the centre at a multiple of 45 degrees, from the image alone.
double measured_radius(const FrameView& view, const Eigen::Vector2d& centre, int du, int dv,
                       double background) {
  const double step = std::hypot(du, dv);
  int best = -1;
  double best_value = 0;
  for (int k = 5; k < 1000; ++k) {
    const int u = static_cast<int>(centre.x()) + k * du;
    const int v = static_cast<int>(centre.y()) + k * dv;
    if (u < 0 || v < 0 || u >= view.width || v >= view.height) break;
    const double value = view.at(u, v) - background;
    if (value > best_value) {
      best_value = value;
      best = k;
    }
  }
  if (best < 0) return -1;
  const auto at = [&](int k) {
    return view.at(static_cast<int>(centre.x()) + k * du, static_cast<int>(centre.y()) + k * dv) - background;
  };
  return log_parabola_peak(best * step, step, at(best - 1), at(best), at(best + 1));
}

}  // namespace

TEST(VirtualSensor, BrightestPixelAlongARayIsAtTheModelRadius) {
  SimulationConfig c = clean("corridor");
  c.frames = 3;
  VirtualSensor sensor(c);
  const Image img = render(sensor, 1);
  const auto truth = sensor.ray_truth(1);
  const int n = sensor.sensor().extraction.rays;
  const double background = c.render.ambient * 257.0;
  const int dirs[][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {1, -1}};
  for (const auto& d : dirs) {
    const double phi = std::atan2(d[1], d[0]);
    const int ray = static_cast<int>(std::lround((phi < 0 ? phi + 2 * kPi : phi) / (2 * kPi) * n)) % n;
    ASSERT_TRUE(truth[static_cast<std::size_t>(ray)].hit) << "ray " << ray;
    const double r = measured_radius(img.view, sensor.true_sensor().center, d[0], d[1], background);
    EXPECT_NEAR(r, truth[static_cast<std::size_t>(ray)].radius, 0.01) << "direction " << d[0] << "," << d[1];
  }
}

TEST(VirtualSensor, DefocusWidensTheLineAwayFromFocus) {
  SimulationConfig c = clean("corridor");
  c.frames = 1;
  c.render.focus_radius = 300;
  c.render.defocus_rate = 0.005;
  VirtualSensor sensor(c);
  const Image img = render(sensor, 0);
  const auto truth = sensor.ray_truth(0);
  ASSERT_TRUE(truth[0].hit);
  const double r_line = truth[0].radius;
  const double expected = std::hypot(c.render.line_sigma, 0.005 * (r_line - 300));
  // Along the row through the centre (ray 0): the log-profile's curvature gives sigma.
  const double background = c.render.ambient * 257.0;
  const int k = static_cast<int>(std::lround(r_line));
  const auto at = [&](int dk) { return std::log(img.view.at(1160 + k + dk, 864) - background); };
  const double sigma = 1.0 / std::sqrt(-(at(-1) - 2 * at(0) + at(1)));
  EXPECT_NEAR(sigma, expected, 0.02 * expected);
  EXPECT_NEAR(measured_radius(img.view, sensor.true_sensor().center, 1, 0, background), r_line, 0.01);
}

TEST(VirtualSensor, PipeRangesMatchTheCircle) {
  SimulationConfig c = default_simulation_config("pipe");
  c.frames = 50;
  VirtualSensor sensor(c);
  const SensorModel model(sensor.true_sensor());
  const Eigen::Isometry3d pose = sensor.sensor_pose(31);
  const auto truth = sensor.ray_truth(31);
  const Eigen::Vector2d axis(c.pipe.axis_offset.x(), c.drive.sensor_height + c.pipe.axis_offset.y());
  for (int i = 0; i < model.config().extraction.rays; i += 7) {
    const double phi = model.ray_angle(i);
    if (!model.in_fan(phi)) continue;
    ASSERT_TRUE(truth[static_cast<std::size_t>(i)].hit);
    // The pipe runs along x: solve |(o + t d)_yz - axis| = R in the yz-plane.
    const Eigen::Vector3d o = pose * Eigen::Vector3d(0, 0, -model.baseline());
    const Eigen::Vector3d d = pose.linear() * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
    const Eigen::Vector2d oy(o.y() - axis.x(), o.z() - axis.y());
    const Eigen::Vector2d dy(d.y(), d.z());
    const double a = dy.squaredNorm();
    const double b = 2 * oy.dot(dy);
    const double cc = oy.squaredNorm() - c.pipe.radius * c.pipe.radius;
    const double t = (-b + std::sqrt(b * b - 4 * a * cc)) / (2 * a);
    EXPECT_NEAR(truth[static_cast<std::size_t>(i)].range, t, 1e-9) << i;
  }
}

TEST(VirtualSensor, TruthRadiusFollowsTheForwardModel) {
  SimulationConfig c = clean("board");
  VirtualSensor sensor(c);
  const SensorModel model(sensor.true_sensor());
  const auto truth = sensor.ray_truth(0);
  int hits = 0;
  for (const auto& t : truth) {
    if (!t.hit) continue;
    ++hits;
    EXPECT_NEAR(t.radius, model.pixel_radius_from_range(t.range), 1e-9);
    EXPECT_NEAR(model.range_from_pixel_radius(t.radius), t.range, 1e-9);
  }
  EXPECT_GT(hits, 10);
}

TEST(VirtualSensor, NothingBeyondTheRim) {
  SimulationConfig c = clean("corridor");
  c.frames = 1;
  c.render.rim_radius = 620;  // cuts through the corridor's line (about 550 to 720 px)
  c.render.edge_blur = 0.5;
  VirtualSensor sensor(c);
  const Image img = render(sensor, 0);
  const Eigen::Vector2d centre = sensor.true_sensor().center;
  const int outside = static_cast<int>(std::lround(c.render.outside_level * 257));
  int beyond = 0;
  int lit_inside = 0;
  for (int v = 0; v < img.view.height; ++v) {
    for (int u = 0; u < img.view.width; ++u) {
      const double r = std::hypot(u - centre.x(), v - centre.y());
      if (r > 620 + 4) {
        ++beyond;
        ASSERT_EQ(img.view.at(u, v), outside) << u << "," << v;
      } else if (r < 610 && img.view.at(u, v) > 100 * 257) {
        ++lit_inside;
      }
    }
  }
  EXPECT_GT(beyond, 100000);
  EXPECT_GT(lit_inside, 1000);  // the part of the line inside the rim is drawn
}

TEST(VirtualSensor, LensReflectionAtTheCentre) {
  SimulationConfig c = clean("board");
  VirtualSensor sensor(c);
  const Image img = render(sensor, 0);
  EXPECT_EQ(img.view.at(1160, 864), std::lround(c.render.lens_level * 257));
  EXPECT_EQ(img.view.at(1160 + 80, 864), std::lround(c.render.ambient * 257));
}

TEST(VirtualSensor, BitDepthsAndSaturation) {
  for (const int bits : {8, 12, 16}) {
    SimulationConfig c = clean("board");
    c.render.bit_depth = bits;
    c.render.line_peak = 400;  // above full scale: the line saturates
    c.render.read_noise = 2;
    VirtualSensor sensor(c);
    EXPECT_EQ(sensor.pixel_format(), bits == 8 ? PixelFormat::Mono8 : PixelFormat::Mono16);
    const Image img = render(sensor, 0);
    EXPECT_EQ(img.view.bit_depth, bits);
    const int top = (1 << bits) - 1;
    int saturated = 0;
    int over = 0;
    for (int v = 0; v < img.view.height; ++v) {
      for (int u = 0; u < img.view.width; ++u) {
        const int value = img.view.at(u, v);
        saturated += value == top;
        over += value > top;
      }
    }
    EXPECT_EQ(over, 0) << bits;
    EXPECT_GT(saturated, 50) << bits;
    // The threshold in sensor.json is in the image's own grey levels.
    EXPECT_NEAR(sensor.sensor().extraction.threshold, 20.0 * top / 255.0, 1e-9);
  }
}

TEST(VirtualSensor, DeterministicForASeed) {
  SimulationConfig c = default_simulation_config("corridor");
  c.frames = 2;
  VirtualSensor a(c);
  VirtualSensor b(c);
  const Image ia = render(a, 1);
  const Image ib = render(b, 1);
  EXPECT_EQ(ia.bytes, ib.bytes);
  c.seed = 2;
  VirtualSensor other(c);
  EXPECT_NE(render(other, 1).bytes, ia.bytes);
  // Frame k does not depend on what was rendered before it.
  c.seed = 1;
  VirtualSensor fresh(c);
  EXPECT_EQ(render(fresh, 1).bytes, ia.bytes);
}

TEST(VirtualSensor, CorridorRangesMatchAnIndependentIntersection) {
  SimulationConfig c = default_simulation_config("corridor");
  c.corridor.objects = false;
  c.frames = 200;
  VirtualSensor sensor(c);
  const SensorModel model(sensor.true_sensor());
  const double w = c.corridor.width;
  const double h = c.corridor.height;
  for (const std::size_t k : {0UL, 77UL, 199UL}) {
    const Eigen::Isometry3d pose = sensor.sensor_pose(k);
    const auto truth = sensor.ray_truth(k);
    int in_fan = 0;
    for (int i = 0; i < model.config().extraction.rays; ++i) {
      const double phi = model.ray_angle(i);
      if (!model.in_fan(phi)) {
        EXPECT_FALSE(truth[static_cast<std::size_t>(i)].hit);
        continue;
      }
      ++in_fan;
      const Eigen::Vector3d o = pose * Eigen::Vector3d(0, 0, -model.baseline());
      const Eigen::Vector3d d = pose.linear() * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
      double best = 1e9;
      const auto plane = [&](int axis, double value) {
        if (std::abs(d[axis]) < 1e-12) return;
        const double t = (value - o[axis]) / d[axis];
        if (t > 0) best = std::min(best, t);
      };
      plane(1, w / 2);
      plane(1, -w / 2);
      plane(2, 0);
      plane(2, h);
      ASSERT_TRUE(truth[static_cast<std::size_t>(i)].hit) << "frame " << k << " ray " << i;
      EXPECT_NEAR(truth[static_cast<std::size_t>(i)].range, best, 1e-9);
    }
    EXPECT_GT(in_fan, 1500);
  }
}

TEST(VirtualSensor, CorridorHasObjectsAndEveryInFanRayHits) {
  SimulationConfig c = default_simulation_config("corridor");
  VirtualSensor sensor(c);
  ASSERT_EQ(sensor.frame_count(), 400U);
  EXPECT_TRUE(sensor.moving());
  bool saw_object = false;
  const SensorModel model(sensor.true_sensor());
  for (std::size_t k = 0; k < sensor.frame_count(); k += 7) {
    const auto truth = sensor.ray_truth(k);
    for (int i = 0; i < model.config().extraction.rays; ++i) {
      if (!model.in_fan(model.ray_angle(i))) continue;
      ASSERT_TRUE(truth[static_cast<std::size_t>(i)].hit) << "frame " << k << " ray " << i;
      saw_object |= truth[static_cast<std::size_t>(i)].surface >= 4;  // after floor, ceiling, walls
    }
  }
  EXPECT_TRUE(saw_object);
  const auto odo = sensor.odometry();
  ASSERT_GT(odo.size(), 10U);
  EXPECT_LT(odo.front().timestamp_ns, sensor.frame_info(0).device_timestamp_ns);
  EXPECT_GT(odo.back().timestamp_ns, sensor.frame_info(399).device_timestamp_ns);
  // 5 mm between frames at 0.4 m/s.
  EXPECT_NEAR((sensor.base_pose(1).translation() - sensor.base_pose(0).translation()).x(), 0.005, 1e-9);
  EXPECT_EQ(sensor.frame_info(1).device_timestamp_ns - sensor.frame_info(0).device_timestamp_ns, 12'500'000);
}

TEST(VirtualSensor, OcclusionHidesPointsTheMirrorCannotSee) {
  SimulationConfig c = default_simulation_config("corridor");
  c.render.occlusion = true;
  VirtualSensor sensor(c);
  const SensorModel model(sensor.true_sensor());
  int hidden = 0;
  for (std::size_t k = 0; k < sensor.frame_count(); k += 4) {
    const auto truth = sensor.ray_truth(k);
    const Eigen::Isometry3d pose = sensor.sensor_pose(k);
    const Eigen::Vector3d focus = pose * Eigen::Vector3d(0, 0, model.focal_length());
    for (int i = 0; i < model.config().extraction.rays; ++i) {
      const double phi = model.ray_angle(i);
      if (!model.in_fan(phi) || truth[static_cast<std::size_t>(i)].hit) continue;
      // A hidden in-fan ray: the laser does meet a surface, but its sight line is blocked.
      const Ray ray{pose * Eigen::Vector3d(0, 0, -model.baseline()),
                    pose.linear() * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0)};
      const auto hit = sensor.scene(k).intersect(ray);
      ASSERT_TRUE(hit.has_value());
      EXPECT_TRUE(sensor.scene(k).blocked(ray.origin + hit->t * ray.direction, focus));
      ++hidden;
    }
  }
  EXPECT_GT(hidden, 20);
}

TEST(VirtualSensor, BoardSegmentIsTheBoardSide) {
  SimulationConfig c = clean("board");
  VirtualSensor sensor(c);
  ASSERT_EQ(sensor.frame_count(), 44U);
  for (std::size_t k = 0; k < sensor.frame_count(); k += 5) {
    const auto segs = sensor.segments(k);
    ASSERT_EQ(segs.size(), 1U) << k;
    EXPECT_TRUE(segs[0].start.free);
    EXPECT_TRUE(segs[0].end.free);
    EXPECT_NEAR(segs[0].length(), 0.310, 1e-9) << k;
  }
  // Truth (board and strips) is rendered with the calibrated parameters, the
  // dataset's sensor.json carries the design ones.
  EXPECT_NEAR(sensor.true_sensor().focal_length, 0.005166, 1e-12);
  EXPECT_NEAR(sensor.true_sensor().baseline, 0.70212, 1e-12);
  EXPECT_NEAR(sensor.sensor().curvature(), 48.22, 1e-9);
  EXPECT_NEAR(sensor.sensor().baseline, 0.7569, 1e-12);
}

TEST(VirtualSensor, BoardEndsAreWhereTheLineFades) {
  SimulationConfig c = clean("board");
  VirtualSensor sensor(c);
  const Image img = render(sensor, 3);
  const auto segs = sensor.segments(3);
  ASSERT_EQ(segs.size(), 1U);
  const Eigen::Vector2d centre = sensor.true_sensor().center;
  const double background = c.render.ambient * 257.0;
  // Peak of the radial profile near angle phi, from the pixels of a thin wedge.
  const auto bilinear = [&](double u, double v) {
    const int u0 = static_cast<int>(std::floor(u));
    const int v0 = static_cast<int>(std::floor(v));
    const double fu = u - u0;
    const double fv = v - v0;
    return (1 - fu) * (1 - fv) * img.view.at(u0, v0) + fu * (1 - fv) * img.view.at(u0 + 1, v0) +
           (1 - fu) * fv * img.view.at(u0, v0 + 1) + fu * fv * img.view.at(u0 + 1, v0 + 1) - background;
  };
  for (const SegmentEnd* end : {&segs[0].start, &segs[0].end}) {
    const double r = (end->pixel - centre).norm();
    const double inward = end == &segs[0].start ? 1.0 : -1.0;  // towards the board
    const auto along = [&](double s) {
      const double phi = end->phi + inward * s / r;
      return bilinear(centre.x() + r * std::cos(phi), centre.y() + r * std::sin(phi));
    };
    const double inside = along(8.0);
    EXPECT_GT(inside, 100 * 257);
    EXPECT_LT(along(-8.0), 0.01 * inside);
    // Where the line falls to half its level (bisection in arc length, pixels).
    double lo = -8;
    double hi = 8;
    for (int i = 0; i < 40; ++i) {
      const double mid = 0.5 * (lo + hi);
      (along(mid) > 0.5 * inside ? hi : lo) = mid;
    }
    EXPECT_NEAR(0.5 * (lo + hi), 0.0, 0.15);
  }
}

TEST(VirtualSensor, StripsGiveLathThicknessSegments) {
  SimulationConfig c = clean("strips");
  VirtualSensor sensor(c);
  for (std::size_t k = 0; k < sensor.frame_count(); ++k) {
    const auto segs = sensor.segments(k);
    ASSERT_EQ(segs.size(), c.strips.laths.size()) << k;
    for (const auto& s : segs) EXPECT_NEAR(s.length(), 0.045, 1e-9);
  }
}

TEST(VirtualSensor, MirrorSceneHasAnEllipticRimAndNoLaser) {
  SimulationConfig c = clean("mirror");
  VirtualSensor sensor(c);
  const auto rim = sensor.mirror_ellipse();
  ASSERT_TRUE(rim.has_value());
  EXPECT_NEAR(rim->major, 2 * 840, 1e-9);  // full axes, as calibration's fit
  EXPECT_NEAR(rim->minor, 2 * 840 * std::cos(1.5 * kPi / 180), 1e-9);
  EXPECT_NEAR(rim->eccentricity(), std::sin(1.5 * kPi / 180), 1e-12);
  const Image img = render(sensor, 0);
  const double a = rim->angle_deg * kPi / 180;
  const Eigen::Vector2d major(std::cos(a), std::sin(a));
  const Eigen::Vector2d minor(-std::sin(a), std::cos(a));
  const auto at = [&](const Eigen::Vector2d& p) {
    return img.view.at(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
  };
  const int level = static_cast<int>(std::lround(c.mirror.level * 257));
  const int outside = static_cast<int>(std::lround(c.render.outside_level * 257));
  EXPECT_EQ(at(rim->center + (rim->major / 2 - 4) * major), level);
  EXPECT_EQ(at(rim->center + (rim->major / 2 + 4) * major), outside);
  EXPECT_EQ(at(rim->center + (rim->minor / 2 - 4) * minor), level);
  EXPECT_EQ(at(rim->center + (rim->minor / 2 + 4) * minor), outside);
  EXPECT_EQ(at(rim->center), std::lround(c.render.lens_level * 257));
  EXPECT_TRUE(sensor.segments(0).empty());
}

TEST(VirtualSensor, TruthDocumentRoundTrips) {
  SimulationConfig c = default_simulation_config("corridor");
  c.frames = 20;
  VirtualSensor sensor(c);
  const SceneTruth truth = SceneTruth::parse(sensor.truth_json(), "truth.json");
  EXPECT_EQ(truth.scene_type(), "corridor");
  ASSERT_EQ(truth.frames().size(), 20U);
  EXPECT_NEAR(truth.sensor().baseline, sensor.true_sensor().baseline, 1e-15);
  const auto rays = sensor.ray_truth(10);
  const SensorModel model(sensor.true_sensor());
  const Eigen::Isometry3d pose = truth.frames()[10].sensor_pose;
  EXPECT_TRUE(pose.isApprox(sensor.sensor_pose(10), 1e-12));
  int checked = 0;
  for (int i = 0; i < model.config().extraction.rays; ++i) {
    const auto& t = rays[static_cast<std::size_t>(i)];
    if (!t.hit) continue;
    const double phi = model.ray_angle(i);
    const Eigen::Vector3d p =
        pose * Eigen::Vector3d(t.range * std::cos(phi), t.range * std::sin(phi), -model.baseline());
    EXPECT_LT(truth.distance(p), 1e-9);
    // A point 5 mm off along the ray is 5 mm (or less, near corners) from the surface.
    const Eigen::Vector3d off = pose * Eigen::Vector3d((t.range + 0.005) * std::cos(phi),
                                                       (t.range + 0.005) * std::sin(phi), -model.baseline());
    EXPECT_GT(truth.distance(off), 0.0005);
    ++checked;
  }
  EXPECT_GT(checked, 1400);
  EXPECT_EQ(truth.frames()[10].rays_visible, checked);
  EXPECT_EQ(truth.frames()[10].rays_in_fan, 1537);

  SimulationConfig b = default_simulation_config("board");
  VirtualSensor board(b);
  const SceneTruth bt = SceneTruth::parse(board.truth_json(), "truth.json");
  ASSERT_EQ(bt.frames().size(), 44U);
  ASSERT_EQ(bt.frames()[7].segments.size(), 1U);
  EXPECT_NEAR(bt.frames()[7].segments[0].length(), 0.31, 1e-9);
  EXPECT_LT(bt.distance(bt.frames()[7].segments[0].start.world, 7), 1e-9);
  EXPECT_THROW(SceneTruth::parse("{\"format\": \"omniprof-truth/1\"}", "bad.json"), FormatError);
  EXPECT_THROW(SceneTruth::parse("not json", "bad.json"), FormatError);
}

TEST(SimSource, IteratesNFramesThenEndOfStream) {
  auto source = open_source("sim:board?frames=3&read_noise=0&seed=4");
  EXPECT_EQ(source->describe(), "sim:board");
  int n = 0;
  std::uint64_t last = 0;
  for (Frame& frame : *source) {
    EXPECT_EQ(frame.view().width, 2320);
    EXPECT_EQ(frame.info().index, static_cast<std::uint64_t>(n));
    last = frame.info().index;
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_EQ(last, 2U);
  EXPECT_EQ(source->next(std::chrono::milliseconds(10)).status, FetchStatus::EndOfStream);
  EXPECT_EQ(source->counters().completed, 3U);
}

TEST(SimSource, BuffersComeFromAFixedPool) {
  SimulationConfig c = default_simulation_config("mirror");
  c.frames = 10;
  SimSource source(c, {0.0, 2});
  EXPECT_EQ(source.next(std::chrono::milliseconds(1)).status, FetchStatus::Timeout);  // not started
  source.start();
  FetchResult a = source.next(std::chrono::milliseconds(100));
  FetchResult b = source.next(std::chrono::milliseconds(100));
  ASSERT_EQ(a.status, FetchStatus::Frame);
  ASSERT_EQ(b.status, FetchStatus::Frame);
  EXPECT_EQ(source.next(std::chrono::milliseconds(5)).status, FetchStatus::Timeout);
  const std::uint8_t* reused = a.frame.view().data;
  a.frame.reset();
  FetchResult c3 = source.next(std::chrono::milliseconds(100));
  ASSERT_EQ(c3.status, FetchStatus::Frame);
  EXPECT_EQ(c3.frame.view().data, reused);
  EXPECT_EQ(c3.frame.info().index, 2U);
}

TEST(SimSource, LiveRateHoldsFramesBackUntilTheyAreDue) {
  // At 0.5 frames/s the second frame is due two seconds after the first.
  auto source = open_source("sim:mirror?frames=2&rate=0.5");
  source->start();
  FetchResult first = source->next(std::chrono::milliseconds(500));
  ASSERT_EQ(first.status, FetchStatus::Frame);
  EXPECT_EQ(source->next(std::chrono::milliseconds(20)).status, FetchStatus::Timeout);
  source->stop();
}

TEST(SimSource, BadOptionsAreNamed) {
  try {
    open_source("sim:corridor?frames=abc");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "frames");
  }
  try {
    open_source("sim:corridor?speeed=1");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "speeed");
  }
  try {
    open_source("sim:garden");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "scene");
  }
}

TEST(SimulationConfig, JsonOverridesAndErrorsNameTheKey) {
  SimulationConfig c = default_simulation_config("corridor");
  apply_simulation_json(c, R"({"scene": "board", "board": {"distances": [1.0, 2.0], "alphas_deg": [10]},
                               "render": {"bit_depth": 12}, "truth": {"baseline": 0.7}})",
                        "scene.json");
  EXPECT_EQ(c.scene, "board");
  EXPECT_EQ(simulation_frame_count(c), 2);
  EXPECT_EQ(c.render.bit_depth, 12);
  EXPECT_DOUBLE_EQ(c.truth.baseline, 0.7);
  const auto key_of = [](const std::string& text) {
    SimulationConfig x = default_simulation_config("corridor");
    try {
      apply_simulation_json(x, text, "scene.json");
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("none");
  };
  EXPECT_EQ(key_of(R"({"render": {"bit_depth": 10}})"), "render.bit_depth");
  EXPECT_EQ(key_of(R"({"corridor": {"widht": 3}})"), "corridor.widht");
  EXPECT_EQ(key_of(R"({"board": {"side": "big"}})"), "board.side");
  EXPECT_EQ(key_of(R"({"strips": {"laths": [{"distance": 0.01}]}})"), "strips.laths");
  EXPECT_THROW(apply_simulation_json(c, "{", "scene.json"), FormatError);
}

TEST(SimulationConfig, SceneFileKeysAreNamedInFullWithSuggestions) {
  const auto error_of = [](const std::string& text, const std::string& source = "scene.json") {
    SimulationConfig x = default_simulation_config("corridor");
    try {
      apply_simulation_json(x, text, source);
    } catch (const ConfigError& e) {
      return std::pair<std::string, std::string>(e.key(), e.what());
    }
    return std::pair<std::string, std::string>("none", "");
  };
  const auto [key, what] = error_of(R"({"render": {"line_sgma": 2}})");
  EXPECT_EQ(key, "render.line_sgma");
  EXPECT_NE(what.find("did you mean 'render.line_sigma'?"), std::string::npos) << what;
  EXPECT_NE(what.find("scene.json"), std::string::npos) << what;
  EXPECT_EQ(error_of(R"({"rendr": {}})").first, "rendr");
  EXPECT_EQ(error_of(R"({"strips": {"laths": [{"distance": 1}, {"distanse": 1}]}})").first,
            "strips.laths[1].distanse");
  EXPECT_EQ(error_of(R"({"scene": "coridor"})").first, "scene");
  EXPECT_EQ(error_of(R"({"seed": -1})").first, "seed");
  EXPECT_EQ(error_of(R"({"frames": 1e12})").first, "frames");
  EXPECT_EQ(error_of(R"({"pipe": {"axis_offset": [1]}})").first, "pipe.axis_offset");
  // The embedded sensor file's keys are named under "sensor".
  std::string sensor = to_json(default_sensor_config());
  const auto nested =
      error_of(R"({"sensor": )" + sensor.replace(sensor.find("\"rays\""), 6, "\"rais\"") + "}");
  EXPECT_EQ(nested.first, "sensor.extraction.rais");
  SensorConfig bad = default_sensor_config();
  const std::string wide = to_json(bad).replace(to_json(bad).find("2320"), 4, "0");
  EXPECT_EQ(error_of(R"({"sensor": )" + wide + "}").first, "sensor.camera.width");
}

TEST(SimulationConfig, SceneFileInYaml) {
  SimulationConfig c = default_simulation_config("corridor");
  apply_simulation_json(
      c, "scene: board\nboard: {distances: [1.0, 2.0], alphas_deg: [10]}\nrender:\n  bit_depth: 12\n",
      "scene.yaml");
  EXPECT_EQ(c.scene, "board");
  EXPECT_EQ(c.render.bit_depth, 12);
}

TEST(SimSource, OptionValuesAreCheckedByTheReader) {
  const auto key_of = [](const std::string& uri) {
    try {
      open_source(uri);
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("none");
  };
  EXPECT_EQ(key_of("sim:corridor?frames=99999999999"), "frames");
  EXPECT_EQ(key_of("sim:corridor?frames=2.5"), "frames");
  EXPECT_EQ(key_of("sim:corridor?seed=-4"), "seed");
  EXPECT_EQ(key_of("sim:corridor?read_noise=nan"), "read_noise");
  EXPECT_EQ(key_of("sim:corridor?rate=fast"), "rate");
  EXPECT_EQ(key_of("sim:corridor?buffers=0"), "buffers");
  try {
    open_source("sim:corridor?frame=3");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'frames'?"), std::string::npos) << e.what();
  }
}
