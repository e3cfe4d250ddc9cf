// SPDX-License-Identifier: BSD-3-Clause
// Mirror rim fits on anti-aliased ellipses drawn by OpenCV with known parameters.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "omniprof/calibration/mirror_center.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

struct Truth {
  Eigen::Vector2d center;
  double major, minor;  // full lengths
  int angle_deg;
};

// A lit disk (grey `level` on black) rendered by exact area coverage (16 x 16
// subsamples on boundary pixels): the reference for axes and eccentricity.
cv::Mat draw_mirror(int width, int height, const Truth& t, int level = 180, double noise = 0, int hole = 0,
                    unsigned seed = 1) {
  cv::Mat f(height, width, CV_32F, cv::Scalar(0));
  const double th = t.angle_deg * CV_PI / 180.0;
  const double a = t.major / 2, b = t.minor / 2;
  const auto inside = [&](double u, double v) {
    const double du = u - t.center.x(), dv = v - t.center.y();
    const double x = std::cos(th) * du + std::sin(th) * dv, y = -std::sin(th) * du + std::cos(th) * dv;
    return x * x / (a * a) + y * y / (b * b) <= 1.0;
  };
  const auto radius = [&](double u, double v) { return std::hypot(u - t.center.x(), v - t.center.y()); };
  constexpr int kSub = 16;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const double r = radius(u, v);
      if (r > a + 2) continue;
      double cover = 1.0;
      if (r > b - 2) {
        int n = 0;
        for (int j = 0; j < kSub; ++j)
          for (int i = 0; i < kSub; ++i) n += inside(u - 0.5 + (i + 0.5) / kSub, v - 0.5 + (j + 0.5) / kSub);
        cover = n / double(kSub * kSub);
      }
      f.at<float>(v, u) = static_cast<float>(level * cover);
    }
  }
  if (hole > 0) {
    cv::circle(f, cv::Point(static_cast<int>(t.center.x()), static_cast<int>(t.center.y())), hole,
               cv::Scalar(5), cv::FILLED, cv::LINE_AA);
  }
  if (noise > 0) {
    cv::Mat n(f.size(), CV_32F);
    cv::RNG rng(seed);
    rng.fill(n, cv::RNG::NORMAL, 0, noise);
    f += n;
  }
  cv::Mat img;
  f.convertTo(img, CV_8U);  // rounds and saturates
  return img;
}

// OpenCV's own anti-aliased fill, which grows the polygon by about 0.6 px a side:
// it checks the centre only.
cv::Mat draw_mirror_opencv(int width, int height, const Truth& t) {
  cv::Mat img(height, width, CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> fixed;
  const double th = t.angle_deg * CV_PI / 180.0;
  for (int i = 0; i < 720; ++i) {
    const double s = i * CV_PI / 360.0;
    const double x = t.major / 2 * std::cos(s), y = t.minor / 2 * std::sin(s);
    fixed.emplace_back(
        static_cast<int>(std::lround((t.center.x() + std::cos(th) * x - std::sin(th) * y) * 256)),
        static_cast<int>(std::lround((t.center.y() + std::sin(th) * x + std::cos(th) * y) * 256)));
  }
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{fixed}, cv::Scalar(200), cv::LINE_AA, 8);
  return img;
}

FrameView view_of(const cv::Mat& img) {
  FrameView v;
  v.data = img.data;
  v.width = img.cols;
  v.height = img.rows;
  v.stride = static_cast<std::ptrdiff_t>(img.step);
  v.format = img.depth() == CV_8U ? PixelFormat::Mono8 : PixelFormat::Mono16;
  v.bit_depth = img.depth() == CV_8U ? 8 : 12;
  return v;
}

void expect_close(const MirrorFrameFit& fit, const Truth& t, double tol_center) {
  ASSERT_EQ(fit.status, MirrorFitStatus::Ok) << fit.reason;
  EXPECT_NEAR(fit.ellipse.center.x(), t.center.x(), tol_center);
  EXPECT_NEAR(fit.ellipse.center.y(), t.center.y(), tol_center);
  EXPECT_NEAR(fit.ellipse.major, t.major, 0.2);
  EXPECT_NEAR(fit.ellipse.minor, t.minor, 0.2);
  const double e = std::sqrt(1 - (t.minor / t.major) * (t.minor / t.major));
  EXPECT_NEAR(fit.ellipse.eccentricity(), e, 0.01);
  if (t.major - t.minor > 5)
    EXPECT_NEAR(std::remainder(fit.ellipse.angle_deg - t.angle_deg, 180.0), 0.0, 0.5);
}

TEST(MirrorCenter, SubpixelCentreOfTiltedRim) {
  const Truth t{{321.37, 242.81}, 400.0, 380.0, 30};
  const cv::Mat img = draw_mirror(640, 480, t);
  const MirrorFrameFit fit = fit_mirror(view_of(img));
  expect_close(fit, t, 0.05);
  EXPECT_LT(fit.rms_residual, 0.1);
}

TEST(MirrorCenter, CentreOfAnOpenCvDrawnEllipse) {
  const Truth t{{318.73, 236.18}, 380.0, 350.0, 60};
  const MirrorFrameFit fit = fit_mirror(view_of(draw_mirror_opencv(640, 480, t)));
  ASSERT_EQ(fit.status, MirrorFitStatus::Ok) << fit.reason;
  EXPECT_LT((fit.ellipse.center - t.center).norm(), 0.05);
  EXPECT_NEAR(fit.ellipse.angle_deg, 60.0, 0.5);
}

TEST(MirrorCenter, SubpixelRefinementBeatsThePixelBoundary) {
  // The binary contour sits inside the rim by about half a pixel: the refinement
  // removes that bias from the axes.
  const Truth t{{300.6, 250.2}, 420.0, 400.0, 10};
  const cv::Mat img = draw_mirror(640, 520, t);
  MirrorFitSettings raw;
  raw.subpixel = false;
  const MirrorFrameFit coarse = fit_mirror(view_of(img), raw);
  const MirrorFrameFit fine = fit_mirror(view_of(img));
  ASSERT_EQ(coarse.status, MirrorFitStatus::Ok);
  ASSERT_EQ(fine.status, MirrorFitStatus::Ok);
  EXPECT_LT(std::abs(fine.ellipse.major - t.major), std::abs(coarse.ellipse.major - t.major));
  EXPECT_LT(std::abs(fine.ellipse.major - t.major), 0.1);
  EXPECT_LT((fine.ellipse.center - t.center).norm(), 0.05);
}

TEST(MirrorCenter, FullSizeFrameWithLensReflectionAndNoise) {
  const Truth t{{1162.3, 860.9}, 1640.0, 1600.0, 75};
  const cv::Mat img = draw_mirror(2320, 1728, t, 120, 4.0, 150);
  expect_close(fit_mirror(view_of(img)), t, 0.1);
}

TEST(MirrorCenter, SixteenBitFrames) {
  const Truth t{{320.2, 240.7}, 300.0, 290.0, 120};
  cv::Mat img8 = draw_mirror(640, 480, t, 200);
  cv::Mat img16;
  img8.convertTo(img16, CV_16U, 16.0);  // 12-bit data
  MirrorFitSettings s;
  s.threshold = 320;
  expect_close(fit_mirror(view_of(img16), s), t, 0.05);
}

TEST(MirrorCenter, RejectsFramesSayingWhy) {
  const cv::Mat dark(480, 640, CV_8UC1, cv::Scalar(3));
  const MirrorFrameFit none = fit_mirror(view_of(dark));
  EXPECT_EQ(none.status, MirrorFitStatus::NoMirror);
  EXPECT_NE(none.reason.find("light the mirror"), std::string::npos);

  const cv::Mat cut = draw_mirror(640, 480, {{330, 240}, 600, 560, 0});
  const MirrorFrameFit border = fit_mirror(view_of(cut));
  EXPECT_EQ(border.status, MirrorFitStatus::TouchesBorder);
  EXPECT_NE(border.reason.find("image edge"), std::string::npos);

  cv::Mat small(480, 640, CV_8UC1, cv::Scalar(0));
  cv::circle(small, {300, 200}, 10, cv::Scalar(200), cv::FILLED);
  EXPECT_EQ(fit_mirror(view_of(small)).status, MirrorFitStatus::BoundaryTooShort);

  cv::Mat lens(480, 640, CV_8UC1, cv::Scalar(0));
  cv::circle(lens, {320, 240}, 40, cv::Scalar(30), cv::FILLED, cv::LINE_AA);
  const MirrorFrameFit tiny = fit_mirror(view_of(lens));
  EXPECT_EQ(tiny.status, MirrorFitStatus::TooSmall) << tiny.reason;
  EXPECT_NE(tiny.reason.find("light the whole mirror"), std::string::npos);

  cv::Mat occluded = draw_mirror(640, 480, {{320, 240}, 400, 400, 0});
  cv::rectangle(occluded, cv::Rect(300, 20, 60, 120), cv::Scalar(0), cv::FILLED);
  const MirrorFrameFit poor = fit_mirror(view_of(occluded));
  EXPECT_EQ(poor.status, MirrorFitStatus::PoorFit);
  EXPECT_NE(poor.reason.find("not an ellipse"), std::string::npos);
}

TEST(MirrorCenter, MeanAndSpreadOverFrames) {
  const Truth t{{320.4, 240.6}, 400.0, 392.0, 45};
  MirrorCalibrator cal;
  for (unsigned i = 0; i < 5; ++i) {
    const cv::Mat img = draw_mirror(640, 480, t, 150, 3.0, 40, i + 1);
    cal.add(view_of(img), i);
  }
  const cv::Mat dark(480, 640, CV_8UC1, cv::Scalar(0));
  cal.add(view_of(dark), 5);
  const MirrorCalibration r = cal.result();
  EXPECT_EQ(r.frames_used, 5u);
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_EQ(r.rejected[0].frame, 5u);
  EXPECT_LT((r.ellipse.center - t.center).norm(), 0.05);
  EXPECT_GT(r.center_std.x(), 0.0);
  EXPECT_LT(r.center_std.x(), 0.05);
  EXPECT_NEAR(r.ellipse.angle_deg, 45.0, 2.0);
}

TEST(MirrorCenter, NoUsableFrameIsACalibrationError) {
  MirrorCalibrator cal;
  const cv::Mat dark(480, 640, CV_8UC1, cv::Scalar(0));
  cal.add(view_of(dark), 0);
  try {
    (void)cal.result();
    FAIL() << "expected CalibrationError";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("light the mirror"), std::string::npos);
  }
}

TEST(MirrorCenter, AlignmentAdviceSaysWhichWay) {
  Ellipse e;
  e.center = {322.0, 237.5};
  e.major = 400;
  e.minor = 396;
  e.angle_deg = 20;
  const AlignmentAdvice a = alignment_advice(e, 640, 480);
  EXPECT_NEAR(a.offset.x(), 2.5, 1e-12);
  EXPECT_NEAR(a.offset.y(), -2.0, 1e-12);
  EXPECT_FALSE(a.centred);
  EXPECT_FALSE(a.square);
  EXPECT_NE(a.text.find("left"), std::string::npos);
  EXPECT_NE(a.text.find("down"), std::string::npos);
  EXPECT_NEAR(a.tilt_deg, std::asin(e.eccentricity()) * 180 / CV_PI, 1e-9);
  e.center = {319.6, 239.4};
  e.minor = 400;
  const AlignmentAdvice ok = alignment_advice(e, 640, 480);
  EXPECT_TRUE(ok.centred);
  EXPECT_TRUE(ok.square);
}

}  // namespace
}  // namespace omniprof
