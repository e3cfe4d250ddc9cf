// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/target_edges.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "image.hpp"
#include "omniprof/calibration/ellipse.hpp"
#include "omniprof/calibration/settings_validation.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

constexpr double kRadialStep = 0.5;  // pixels between samples across the line
constexpr int kDegree = 3;           // r(phi) of a straight segment over <= 20 degrees: < 0.01 px residual

struct Component {
  int label = 0;
  std::vector<Eigen::Vector2d> pixels;  // above threshold, in the grown region
};

struct Geometry {
  Eigen::Vector2d center;
  double r_min, r_max;
  PixelRect bounds;  // ROI or the whole image
};

double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  return *mid;
}

// Least-squares polynomial in a normalised abscissa (keeps the normal equations well conditioned).
struct Polynomial {
  Eigen::VectorXd c;
  double t0 = 0, scale = 1;
  double operator()(double t) const {
    const double x = (t - t0) / scale;
    double y = 0;
    for (int i = static_cast<int>(c.size()) - 1; i >= 0; --i) y = y * x + c[i];
    return y;
  }
};

bool fit_polynomial(const std::vector<double>& t, const std::vector<double>& y, int degree, Polynomial& p) {
  if (t.size() < static_cast<std::size_t>(degree + 3)) return false;
  const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
  p.t0 = 0.5 * (*lo + *hi);
  p.scale = std::max(0.5 * (*hi - *lo), 1e-12);
  Eigen::MatrixXd A(static_cast<Eigen::Index>(t.size()), degree + 1);
  Eigen::VectorXd b(static_cast<Eigen::Index>(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double x = (t[i] - p.t0) / p.scale;
    double xp = 1;
    for (int d = 0; d <= degree; ++d, xp *= x) A(static_cast<Eigen::Index>(i), d) = xp;
    b[static_cast<Eigen::Index>(i)] = y[i];
  }
  p.c = A.colPivHouseholderQr().solve(b);
  return p.c.allFinite();
}

// Why an end at (phi, uv, r) may be cut off by something other than the target; empty if it is not.
std::string end_cut(const SensorModel& model, const Geometry& g, const EdgeSettings& s, double phi,
                    const Eigen::Vector2d& uv) {
  const double m = s.fan_margin_deg * std::numbers::pi / 180.0;
  if (!model.in_fan(phi - m) || !model.in_fan(phi + m)) {
    return fmt::format("an end at {:.2f} deg is at the laser fan's limit", phi * 180.0 / std::numbers::pi);
  }
  const double r = (uv - g.center).norm();
  const double bm = s.border_margin;
  if (r < g.r_min + bm || r > g.r_max - bm) {
    return fmt::format("an end at radius {:.1f} px is at the r_min/r_max limit of the image annulus", r);
  }
  if (uv.x() < g.bounds.u0 + bm || uv.y() < g.bounds.v0 + bm || uv.x() > g.bounds.u1 - 1 - bm ||
      uv.y() > g.bounds.v1 - 1 - bm) {
    return fmt::format("an end at ({:.1f}, {:.1f}) is at the edge of the image or ROI", uv.x(), uv.y());
  }
  return {};
}

bool polar_segment(const cv::Mat& image, const cv::Mat& labels, const Component& comp, const Geometry& g,
                   const SensorModel& model, const EdgeSettings& s, SegmentEnds& out, std::string& why) {
  // Angles relative to the region's mean direction: no wrap-around inside a region.
  Eigen::Vector2d mean_dir = Eigen::Vector2d::Zero();
  for (const auto& p : comp.pixels) mean_dir += (p - g.center).normalized();
  const double phi0 = std::atan2(mean_dir.y(), mean_dir.x());
  double lo = 1e9, hi = -1e9, r_lo = 1e9, r_hi = 0, r_sum = 0;
  for (const auto& p : comp.pixels) {
    const Eigen::Vector2d d = p - g.center;
    const double a = std::remainder(std::atan2(d.y(), d.x()) - phi0, 2.0 * std::numbers::pi);
    const double r = d.norm();
    lo = std::min(lo, a);
    hi = std::max(hi, a);
    r_lo = std::min(r_lo, r);
    r_hi = std::max(r_hi, r);
    r_sum += r;
  }
  const double r_mean = r_sum / static_cast<double>(comp.pixels.size());
  out.length_px = (hi - lo) * r_mean;
  if (out.length_px < s.min_length) {
    why = fmt::format("a lit region at {:.1f} deg spans only {:.1f} px along the line",
                      phi0 * 180 / std::numbers::pi, out.length_px);
    return false;
  }
  if (const double width = static_cast<double>(comp.pixels.size()) / out.length_px; width > s.max_width) {
    why = fmt::format(
        "a lit region at {:.1f} deg is {:.0f} px wide, not a laser line (ambient light? lower the "
        "exposure or raise the threshold)",
        phi0 * 180 / std::numbers::pi, width);
    return false;
  }
  const double dphi = s.step / r_mean;
  const double margin = (s.half_width + 2.0 * s.dilation + 6.0) / r_mean;
  const double a0 = lo - margin;
  const int count = static_cast<int>(std::ceil((hi + margin - a0) / dphi)) + 1;
  const auto angle = [&](int k) { return phi0 + a0 + k * dphi; };

  // Pass 1: centre-of-mass radius of the region's own light along each direction.
  std::vector<double> com(static_cast<std::size_t>(count), 0.0), weight(static_cast<std::size_t>(count), 0.0);
  for (int k = 0; k < count; ++k) {
    const double c = std::cos(angle(k)), sn = std::sin(angle(k));
    double w = 0, wr = 0;
    for (double r = r_lo - s.half_width; r <= r_hi + s.half_width; r += kRadialStep) {
      const double u = g.center.x() + r * c, v = g.center.y() + r * sn;
      const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
      if (iu < 0 || iv < 0 || iu >= labels.cols || iv >= labels.rows || labels.at<int>(iv, iu) != comp.label)
        continue;
      const double x = detail::sample_bilinear(image, u, v) - s.threshold;
      if (x > 0) {
        w += x;
        wr += x * r;
      }
    }
    weight[static_cast<std::size_t>(k)] = w;
    com[static_cast<std::size_t>(k)] = w > 0 ? wr / w : 0.0;
  }
  std::vector<double> mid_weights;
  const auto central = [&](int k) {
    const double a = a0 + k * dphi;
    return a > lo + 0.2 * (hi - lo) && a < hi - 0.2 * (hi - lo);
  };
  for (int k = 0; k < count; ++k) {
    if (central(k)) mid_weights.push_back(weight[static_cast<std::size_t>(k)]);
  }
  const double strong = 0.5 * median(mid_weights);
  std::vector<double> t, y;
  for (int k = 0; k < count; ++k) {
    if (weight[static_cast<std::size_t>(k)] > strong && strong > 0) {
      t.push_back(a0 + k * dphi);
      y.push_back(com[static_cast<std::size_t>(k)]);
    }
  }
  Polynomial curve;
  if (!fit_polynomial(t, y, kDegree, curve)) {
    why = fmt::format("a lit region at {:.1f} deg has too few bright samples to follow the line",
                      phi0 * 180 / std::numbers::pi);
    return false;
  }
  // One round of rejecting stray samples (speckle, a neighbouring reflection).
  double ss = 0;
  for (std::size_t i = 0; i < t.size(); ++i) ss += (y[i] - curve(t[i])) * (y[i] - curve(t[i]));
  double rms = std::sqrt(ss / static_cast<double>(t.size()));
  {
    std::vector<double> t2, y2;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (std::abs(y[i] - curve(t[i])) <= 3.0 * rms + 1e-9) {
        t2.push_back(t[i]);
        y2.push_back(y[i]);
      }
    }
    if (t2.size() < t.size() && fit_polynomial(t2, y2, kDegree, curve)) {
      ss = 0;
      for (std::size_t i = 0; i < t2.size(); ++i) ss += (y2[i] - curve(t2[i])) * (y2[i] - curve(t2[i]));
      rms = std::sqrt(ss / static_cast<double>(t2.size()));
      t = std::move(t2);
    }
  }

  // Pass 2: light integrated across the fitted curve, against the background just
  // outside it. Light outside the ROI and the annulus does not count, so a line cut
  // there ends there, and end_cut() says so.
  const auto sample = [&](double u, double v, double fallback) {
    const double r = std::hypot(u - g.center.x(), v - g.center.y());
    if (u < g.bounds.u0 || v < g.bounds.v0 || u > g.bounds.u1 - 1 || v > g.bounds.v1 - 1 || r < g.r_min ||
        r > g.r_max) {
      return fallback;
    }
    return detail::sample_bilinear(image, u, v);
  };
  std::vector<double> ring;
  for (int k = 0; k < count; k += 4) {
    const double c = std::cos(angle(k)), sn = std::sin(angle(k));
    const double rc = curve(a0 + k * dphi);
    for (double off : {-s.half_width - 2.0, s.half_width + 2.0}) {
      const double u = g.center.x() + (rc + off) * c, v = g.center.y() + (rc + off) * sn;
      const double x = sample(u, v, std::numeric_limits<double>::quiet_NaN());
      if (!std::isnan(x)) ring.push_back(x);
    }
  }
  const double background = median(ring);
  std::vector<double> profile(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double c = std::cos(angle(k)), sn = std::sin(angle(k));
    const double rc = curve(a0 + k * dphi);
    double sum = 0;
    for (double off = -s.half_width; off <= s.half_width + 1e-9; off += kRadialStep) {
      sum += sample(g.center.x() + (rc + off) * c, g.center.y() + (rc + off) * sn, background) - background;
    }
    profile[static_cast<std::size_t>(k)] = sum * kRadialStep;
  }
  std::vector<double> plateau_samples;
  for (int k = 0; k < count; ++k) {
    if (central(k)) plateau_samples.push_back(profile[static_cast<std::size_t>(k)]);
  }
  const double plateau = median(plateau_samples);
  if (!(plateau > 0)) {
    why = fmt::format("a lit region at {:.1f} deg is no brighter than its surroundings",
                      phi0 * 180 / std::numbers::pi);
    return false;
  }
  std::vector<double> dev;
  for (double x : plateau_samples) dev.push_back(std::abs(x - plateau));
  const double noise = 1.4826 * median(dev);
  const double half = 0.5 * plateau;
  out.plateau = plateau;

  // Each end: scanning in from outside, the first sample at or above half the plateau;
  // the crossing is interpolated between it and its outer neighbour.
  for (int e = 0; e < 2; ++e) {
    const int step = e == 0 ? 1 : -1;
    int k = e == 0 ? 0 : count - 1;
    while (k >= 0 && k < count && profile[static_cast<std::size_t>(k)] < half) k += step;
    const int outer = k - step;
    if (k < 0 || k >= count || outer < 0 || outer >= count) {
      why = fmt::format(
          "the line at {:.1f} deg does not fade out at its ends (is it saturated or joined to other light?)",
          phi0 * 180 / std::numbers::pi);
      return false;
    }
    const double p_in = profile[static_cast<std::size_t>(k)],
                 p_out = profile[static_cast<std::size_t>(outer)];
    const double f = (half - p_out) / (p_in - p_out);
    const double a = a0 + (outer + f * (k - outer)) * dphi;
    const double phi = phi0 + a;
    const double r = curve(a);
    const Eigen::Vector2d uv = g.center + r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    if (std::string cut = end_cut(model, g, s, phi, uv); !cut.empty()) {
      why = "a segment was not used: " + cut;
      return false;
    }
    const double slope = std::abs(p_in - p_out) / s.step;  // per pixel along the line
    const double along = noise / slope;
    // Standard error of the cubic at the end of its span: about 2 rms / sqrt(independent samples).
    const double independent = static_cast<double>(t.size()) * s.step;
    const double fitted = independent > 1 ? rms * 2.0 / std::sqrt(independent) : rms;
    out.ends[e] = uv;
    out.phi[e] = std::remainder(phi, 2.0 * std::numbers::pi);
    out.sigma[e] = std::max(std::hypot(along, fitted), 0.01);
  }
  return true;
}

// The paper's method: the ellipse with the region's second moments (Halcon's
// elliptic_axis); its major axis' ends. Curvature and the moment normalisation make
// it long by up to L (2 / sqrt(3) - 1) on a straight line; docs/calibration.md measures it.
bool ellipse_segment(const Component& comp, const Geometry& g, const SensorModel& model,
                     const EdgeSettings& s, SegmentEnds& out, std::string& why) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : comp.pixels) mean += p;
  mean /= static_cast<double>(comp.pixels.size());
  double m20 = 0, m02 = 0, m11 = 0;
  for (const auto& p : comp.pixels) {
    const Eigen::Vector2d d = p - mean;
    m20 += d.x() * d.x();
    m02 += d.y() * d.y();
    m11 += d.x() * d.y();
  }
  const double n = static_cast<double>(comp.pixels.size());
  m20 /= n;
  m02 /= n;
  m11 /= n;
  const double ra = std::sqrt(2.0 * (m20 + m02 + std::hypot(m20 - m02, 2.0 * m11)));
  const double th = 0.5 * std::atan2(2.0 * m11, m20 - m02);
  out.length_px = 2.0 * ra;
  if (out.length_px < s.min_length) {
    why = fmt::format("a lit region spans only {:.1f} px", out.length_px);
    return false;
  }
  if (const double width = n / out.length_px; width > s.max_width) {
    why = fmt::format(
        "a lit region is {:.0f} px wide, not a laser line (ambient light? lower the exposure or raise "
        "the threshold)",
        width);
    return false;
  }
  const Eigen::Vector2d dir(std::cos(th), std::sin(th));
  Eigen::Vector2d ends[2] = {mean - ra * dir, mean + ra * dir};
  double phis[2];
  for (int e = 0; e < 2; ++e) {
    const Eigen::Vector2d d = ends[e] - g.center;
    phis[e] = std::atan2(d.y(), d.x());
  }
  const int first = std::remainder(phis[1] - phis[0], 2.0 * std::numbers::pi) < 0 ? 1 : 0;
  for (int e = 0; e < 2; ++e) {
    const int src = (e + first) % 2;
    if (std::string cut = end_cut(model, g, s, phis[src], ends[src]); !cut.empty()) {
      why = "a segment was not used: " + cut;
      return false;
    }
    out.ends[e] = ends[src];
    out.phi[e] = phis[src];
    out.sigma[e] = 0.5;  // no noise model: the pixel quantisation
  }
  return true;
}

}  // namespace

struct TargetEdgeFinder::Impl {
  SensorConfig sensor;
  EdgeSettings settings;
  SensorModel model;
  Geometry g;
  cv::Mat mask;  // ROI and annulus, made once
  cv::Mat kernel;
  cv::Mat binary, grown, labels, stats, centroids;
  std::vector<Component> comps;

  Impl(const SensorConfig& config, const EdgeSettings& s) : sensor(config), settings(s), model(config) {
    const int w = sensor.camera.width, h = sensor.camera.height;
    g.center = sensor.center;
    g.r_min = sensor.extraction.r_min;
    g.r_max = sensor.extraction.r_max > 0 ? sensor.extraction.r_max : h / 2.0;
    g.bounds = s.roi.empty() ? PixelRect{0, 0, w, h} : s.roi;
    g.bounds.u0 = std::clamp(g.bounds.u0, 0, w);
    g.bounds.u1 = std::clamp(g.bounds.u1, 0, w);
    g.bounds.v0 = std::clamp(g.bounds.v0, 0, h);
    g.bounds.v1 = std::clamp(g.bounds.v1, 0, h);
    if (g.bounds.empty()) throw ConfigError("roi", "the region of interest lies outside the image");
    mask = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
    const cv::Point c16(static_cast<int>(std::lround(g.center.x() * 16)),
                        static_cast<int>(std::lround(g.center.y() * 16)));
    cv::circle(mask, c16, static_cast<int>(std::lround(g.r_max * 16)), cv::Scalar(255), cv::FILLED,
               cv::LINE_8, 4);
    cv::circle(mask, c16, static_cast<int>(std::lround(g.r_min * 16)), cv::Scalar(0), cv::FILLED, cv::LINE_8,
               4);
    cv::Mat roi(h, w, CV_8UC1, cv::Scalar(0));
    roi(cv::Rect(g.bounds.u0, g.bounds.v0, g.bounds.u1 - g.bounds.u0, g.bounds.v1 - g.bounds.v0)).setTo(255);
    mask &= roi;
    const int d = std::max(0, s.dilation);
    kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * d + 1, 2 * d + 1));
  }
};

namespace {
// Before Impl precomputes anything from them.
const EdgeSettings& checked(const EdgeSettings& settings) {
  validate(settings);
  return settings;
}
}  // namespace

TargetEdgeFinder::TargetEdgeFinder(const SensorConfig& sensor, const EdgeSettings& settings)
    : impl_(std::make_unique<Impl>(sensor, checked(settings))) {}
TargetEdgeFinder::~TargetEdgeFinder() = default;
const SensorConfig& TargetEdgeFinder::sensor() const { return impl_->sensor; }
const EdgeSettings& TargetEdgeFinder::settings() const { return impl_->settings; }

TargetFrameResult TargetEdgeFinder::find(const FrameView& frame) {
  Impl& m = *impl_;
  const cv::Mat image = detail::as_mat(frame);
  if (frame.width != m.sensor.camera.width || frame.height != m.sensor.camera.height) {
    throw ConfigError("camera",
                      fmt::format("frame is {} x {} but the sensor's camera is {} x {}", frame.width,
                                  frame.height, m.sensor.camera.width, m.sensor.camera.height));
  }
  const EdgeSettings& settings = m.settings;
  TargetFrameResult result;
  cv::compare(image, settings.threshold, m.binary, cv::CMP_GT);
  m.binary &= m.mask;
  cv::dilate(m.binary, m.grown, m.kernel);
  const int n = cv::connectedComponentsWithStats(m.grown, m.labels, m.stats, m.centroids, 8, CV_32S);
  if (n <= 1) {
    result.reason = fmt::format(
        "no laser light above the threshold {} on the target: check that the laser is on, the target is "
        "inside the "
        "fan and the ROI, and the exposure",
        settings.threshold);
    return result;
  }
  m.comps.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    m.comps[static_cast<std::size_t>(i)].label = i;
    m.comps[static_cast<std::size_t>(i)].pixels.clear();
  }
  for (int v = m.g.bounds.v0; v < m.g.bounds.v1; ++v) {
    const auto* b = m.binary.ptr<std::uint8_t>(v);
    const auto* l = m.labels.ptr<int>(v);
    for (int u = m.g.bounds.u0; u < m.g.bounds.u1; ++u) {
      if (b[u] != 0) m.comps[static_cast<std::size_t>(l[u])].pixels.emplace_back(u, v);
    }
  }
  for (int i = 1; i < n; ++i) {
    const Component& comp = m.comps[static_cast<std::size_t>(i)];
    if (comp.pixels.size() < 3) continue;  // isolated hot pixels
    SegmentEnds seg;
    std::string why;
    const bool ok = settings.method == EdgeMethod::PolarProfile
                        ? polar_segment(image, m.labels, comp, m.g, m.model, settings, seg, why)
                        : ellipse_segment(comp, m.g, m.model, settings, seg, why);
    if (ok) {
      result.segments.push_back(seg);
    } else {
      result.rejected.push_back(why);
    }
  }
  std::sort(result.segments.begin(), result.segments.end(),
            [](const SegmentEnds& a, const SegmentEnds& b) { return a.phi[0] < b.phi[0]; });
  if (result.segments.empty()) {
    result.reason = "no complete target segment in the frame";
    if (!result.rejected.empty()) result.reason += ": " + result.rejected.front();
    result.reason += "; place the whole target inside the fan and the image, away from the fan's limits";
  }
  return result;
}

TargetFrameResult find_target_segments(const FrameView& frame, const SensorConfig& sensor,
                                       const EdgeSettings& settings) {
  TargetEdgeFinder finder(sensor, settings);
  return finder.find(frame);
}

}  // namespace omniprof
