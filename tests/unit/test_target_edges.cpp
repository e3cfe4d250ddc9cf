// SPDX-License-Identifier: BSD-3-Clause
// Segment ends of a board's laser line, rendered from the sensor model with an
// isotropic Gaussian blur: the true ends are the projections of the board's edges.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "omniprof/calibration/target_edges.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

// The paper's instrument binned 2 x 2 (same geometry, a quarter of the pixels): keeps the tests quick.
SensorConfig true_sensor() {
  SensorConfig c = default_sensor_config(1160, 864);
  c.camera.pixel_size = 14e-6;
  c.extraction.r_min = 30;
  c.focal_length = 0.005166;
  c.baseline = 0.70212;
  return c;
}

struct Rendered {
  cv::Mat image;
  Eigen::Vector2d ends[2];
};

// The segment p0-p1 of the laser plane, imaged through `model`, blurred by sigma px.
void draw_segment(cv::Mat& f, const SensorModel& model, const Eigen::Vector2d& p0, const Eigen::Vector2d& p1,
                  double sigma, double peak) {
  const auto img = [&](const Eigen::Vector2d& p) {
    return model.point_to_pixel({p.x(), p.y(), -model.baseline()});
  };
  const double px_len = (img(p1) - img(p0)).norm();
  const int n = static_cast<int>(px_len / 0.05) + 2;
  const double lambda = peak * std::sqrt(2 * CV_PI) * sigma;
  const int w = static_cast<int>(std::ceil(4 * sigma));
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = img(p0 + (p1 - p0) * (i + 0.0) / n), b = img(p0 + (p1 - p0) * (i + 1.0) / n);
    const Eigen::Vector2d q = 0.5 * (a + b);
    const double ds = (b - a).norm();
    const int u0 = static_cast<int>(std::lround(q.x())), v0 = static_cast<int>(std::lround(q.y()));
    for (int v = v0 - w; v <= v0 + w; ++v) {
      for (int u = u0 - w; u <= u0 + w; ++u) {
        if (u < 0 || v < 0 || u >= f.cols || v >= f.rows) continue;
        const double d2 = (u - q.x()) * (u - q.x()) + (v - q.y()) * (v - q.y());
        f.at<float>(v, u) += static_cast<float>(lambda * ds / (2 * CV_PI * sigma * sigma) *
                                                std::exp(-d2 / (2 * sigma * sigma)));
      }
    }
  }
}

cv::Mat to_image(const cv::Mat& f, double noise, unsigned seed) {
  cv::Mat g = f.clone();
  g += 4.0;  // ambient
  if (noise > 0) {
    cv::Mat n(g.size(), CV_32F);
    cv::RNG rng(seed);
    rng.fill(n, cv::RNG::NORMAL, 0, noise);
    g += n;
  }
  cv::Mat out;
  g.convertTo(out, CV_8U);
  return out;
}

// A board of side `side` centred at `distance` along `dir_deg`, turned by `yaw_deg`.
Rendered board(const SensorConfig& config, double distance, double dir_deg, double yaw_deg = 0,
               double side = 0.31, double noise = 0.8, unsigned seed = 1) {
  const SensorModel model(config);
  const double th = dir_deg * CV_PI / 180, psi = (dir_deg + yaw_deg) * CV_PI / 180;
  const Eigen::Vector2d c = distance * Eigen::Vector2d(std::cos(th), std::sin(th));
  const Eigen::Vector2d t(-std::sin(psi), std::cos(psi));
  const Eigen::Vector2d p0 = c - 0.5 * side * t, p1 = c + 0.5 * side * t;
  cv::Mat f(config.camera.height, config.camera.width, CV_32F, cv::Scalar(0));
  draw_segment(f, model, p0, p1, 1.5, 200);
  Rendered r;
  r.image = to_image(f, noise, seed);
  r.ends[0] = model.point_to_pixel({p0.x(), p0.y(), -config.baseline});
  r.ends[1] = model.point_to_pixel({p1.x(), p1.y(), -config.baseline});
  return r;
}

FrameView view_of(const cv::Mat& img) {
  FrameView v;
  v.data = img.data;
  v.width = img.cols;
  v.height = img.rows;
  v.stride = static_cast<std::ptrdiff_t>(img.step);
  return v;
}

// Error of each found end against the nearest true end.
std::vector<double> end_errors(const SegmentEnds& s, const Rendered& r) {
  std::vector<double> e;
  for (const auto& found : s.ends)
    e.push_back(std::min((found - r.ends[0]).norm(), (found - r.ends[1]).norm()));
  return e;
}

TEST(TargetEdges, PolarProfileFindsBoardEndsToSubpixel) {
  const SensorConfig config = true_sensor();
  double worst = 0;
  for (double d : {0.9, 1.8, 2.7}) {
    for (double dir : {-5.44, 25.96, 100.0}) {
      const Rendered r = board(config, d, dir, 5.0);
      const TargetFrameResult found = find_target_segments(view_of(r.image), config);
      ASSERT_EQ(found.segments.size(), 1u) << found.reason << " at " << d << " m, " << dir << " deg";
      for (double e : end_errors(found.segments[0], r)) {
        EXPECT_LT(e, 0.1) << "at " << d << " m, " << dir << " deg";
        worst = std::max(worst, e);
      }
      for (double s : found.segments[0].sigma) {
        EXPECT_GT(s, 0.0);
        EXPECT_LT(s, 0.2);
      }
    }
  }
  RecordProperty("worst_end_error_px", std::to_string(worst));
}

TEST(TargetEdges, ThePapersEllipseMethodIsCoarser) {
  const SensorConfig config = true_sensor();
  const Rendered r = board(config, 1.2, 15.92);
  EdgeSettings paper;
  paper.method = EdgeMethod::RegionEllipse;
  const TargetFrameResult e = find_target_segments(view_of(r.image), config, paper);
  const TargetFrameResult p = find_target_segments(view_of(r.image), config);
  ASSERT_EQ(e.segments.size(), 1u) << e.reason;
  ASSERT_EQ(p.segments.size(), 1u) << p.reason;
  const auto ee = end_errors(e.segments[0], r), pe = end_errors(p.segments[0], r);
  EXPECT_GT(std::max(ee[0], ee[1]), 5 * std::max(pe[0], pe[1]));
}

TEST(TargetEdges, SeveralLathsInOneFrame) {
  const SensorConfig config = true_sensor();
  const SensorModel model(config);
  cv::Mat f(config.camera.height, config.camera.width, CV_32F, cv::Scalar(0));
  std::vector<Eigen::Vector2d> truth;
  for (double dir : {10.0, 40.0, 70.0}) {
    const double th = dir * CV_PI / 180;
    const Eigen::Vector2d c = 1.3 * Eigen::Vector2d(std::cos(th), std::sin(th)),
                          t(-std::sin(th), std::cos(th));
    draw_segment(f, model, c - 0.0225 * t, c + 0.0225 * t, 1.5, 200);
    for (double s : {-0.0225, 0.0225}) {
      const Eigen::Vector2d p = c + s * t;
      truth.push_back(model.point_to_pixel({p.x(), p.y(), -config.baseline}));
    }
  }
  const cv::Mat img = to_image(f, 0.8, 3);
  EdgeSettings short_segments;
  short_segments.min_length = 10;  // 45 mm at 1.3 m is 15 px on this binned camera
  const TargetFrameResult found = find_target_segments(view_of(img), config, short_segments);
  ASSERT_EQ(found.segments.size(), 3u) << found.reason;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT((found.segments[i].ends[0] - truth[2 * i]).norm(), 0.15);
    EXPECT_LT((found.segments[i].ends[1] - truth[2 * i + 1]).norm(), 0.15);
  }
}

TEST(TargetEdges, RejectsWhatIsNotACompleteSegment) {
  const SensorConfig config = true_sensor();
  const cv::Mat dark(config.camera.height, config.camera.width, CV_8UC1, cv::Scalar(3));
  const TargetFrameResult none = find_target_segments(view_of(dark), config);
  EXPECT_TRUE(none.segments.empty());
  EXPECT_NE(none.reason.find("no laser light"), std::string::npos);

  // Ambient light over the whole mirror is no laser line.
  cv::Mat lit(config.camera.height, config.camera.width, CV_8UC1, cv::Scalar(0));
  cv::circle(lit, {580, 432}, 420, cv::Scalar(120), cv::FILLED);
  const TargetFrameResult ambient = find_target_segments(view_of(lit), config);
  EXPECT_TRUE(ambient.segments.empty());
  EXPECT_NE(ambient.reason.find("not a laser line"), std::string::npos) << ambient.reason;

  // A wall lit across the fan's limit: its end there is the fan's, not the target's.
  const SensorModel model(config);
  cv::Mat f(config.camera.height, config.camera.width, CV_32F, cv::Scalar(0));
  const double a = -50 * CV_PI / 180, b = -30 * CV_PI / 180;
  draw_segment(f, model, 1.5 * Eigen::Vector2d(std::cos(a), std::sin(a)),
               1.5 * Eigen::Vector2d(std::cos(b), std::sin(b)), 1.5, 200);
  // The fan ends at -45 degrees: light beyond it is a reflection the laser cannot make,
  // but the test only needs the line to run through the limit.
  const cv::Mat img = to_image(f, 0.8, 2);
  const TargetFrameResult cut = find_target_segments(view_of(img), config);
  EXPECT_TRUE(cut.segments.empty());
  EXPECT_NE(cut.reason.find("fan"), std::string::npos) << cut.reason;

  // A board cut by the ROI.
  const Rendered r = board(config, 1.0, 20.0);
  EdgeSettings roi;
  const int mid = static_cast<int>(0.5 * (r.ends[0].y() + r.ends[1].y()));
  roi.roi = {0, 0, config.camera.width, mid};
  const TargetFrameResult cropped = find_target_segments(view_of(r.image), config, roi);
  EXPECT_TRUE(cropped.segments.empty());
  EXPECT_NE(cropped.reason.find("edge of the image or ROI"), std::string::npos) << cropped.reason;
}

}  // namespace
}  // namespace omniprof
