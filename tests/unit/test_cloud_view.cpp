// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/plot/cloud_view.hpp"

using namespace omniprof;

namespace {

// A corridor-like cloud: a 2 m x 2.5 m box-section tube along +X, 10 m long.
std::vector<Eigen::Vector3f> tube() {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 200; ++i) {
    const float x = static_cast<float>(i) * 0.05F;
    for (int j = 0; j < 180; ++j) {
      const float t = static_cast<float>(j) / 180.0F * 9.0F;  // along the 9 m perimeter
      if (t < 2) {
        pts.emplace_back(x, -1 + t, 0.0F);
      } else if (t < 4.5F) {
        pts.emplace_back(x, 1.0F, t - 2);
      } else if (t < 6.5F) {
        pts.emplace_back(x, 1 - (t - 4.5F), 2.5F);
      } else {
        pts.emplace_back(x, -1.0F, 2.5F - (t - 6.5F));
      }
    }
  }
  return pts;
}

int not_background(const RgbImage& img, Rgb bg = {255, 255, 255}) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) n += !(img.at(x, y) == bg);
  }
  return n;
}

CloudViewOptions plain() {
  CloudViewOptions o;
  o.figure.width = 640;
  o.figure.height = 480;
  o.figure.title = "tube";
  return o;
}

}  // namespace

TEST(CloudView, TubeFillsTheView) {
  const auto pts = tube();
  const RgbImage img = render_cloud_view(pts, {}, plain());
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  // The auto-fitted tube covers a good part of the picture, not a speck or everything.
  const int covered = not_background(img);
  EXPECT_GT(covered, 640 * 480 / 6);
  EXPECT_LT(covered, 640 * 480 * 9 / 10);
  CloudViewOptions o = plain();
  o.projection = CloudProjection::Orthographic;
  o.azimuth_deg = -90;
  o.elevation_deg = 90;  // straight down along up, +X to the right
  EXPECT_GT(not_background(render_cloud_view(pts, {}, o)), 640 * 480 / 6);
}

TEST(CloudView, OutliersDoNotShrinkTheView) {
  auto pts = tube();
  const int before = not_background(render_cloud_view(pts, {}, plain()));
  pts.emplace_back(1e5F, -3e4F, 2e4F);
  pts.emplace_back(std::nanf(""), 0.0F, 0.0F);
  const int after = not_background(render_cloud_view(pts, {}, plain()));
  EXPECT_NEAR(after, before, before * 0.05);
}

TEST(CloudView, ValuesGetAColourBar) {
  const auto pts = tube();
  std::vector<float> z;
  for (const auto& p : pts) z.push_back(p.z());
  CloudViewOptions o = plain();
  o.value_label = "height (m)";
  const RgbImage img = render_cloud_view(pts, z, o);
  // Right of the view: the bar's yellow end (viridis' top) and its purple end.
  int yellow = 0, purple = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = img.width * 4 / 5; x < img.width; ++x) {
      const Rgb p = img.at(x, y);
      yellow += p.r > 200 && p.g > 200 && p.b < 100;
      purple += p.r > 50 && p.r < 90 && p.g < 40 && p.b > 70;
    }
  }
  EXPECT_GT(yellow, 100);
  EXPECT_GT(purple, 100);
}

TEST(CloudView, NearerPointsWin) {
  // A small square 1 m above a large one, seen from straight above; the far square
  // comes last so that only the z-buffer keeps the near one on top.
  std::vector<Eigen::Vector3f> pts;
  std::vector<float> values;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      pts.emplace_back(-0.5F + 0.025F * i, -0.5F + 0.025F * j, 1.0F);
      values.push_back(1.0F);
    }
  }
  for (int i = 0; i <= 120; ++i) {
    for (int j = 0; j <= 120; ++j) {
      pts.emplace_back(-1.5F + 0.025F * i, -1.5F + 0.025F * j, 0.0F);
      values.push_back(0.0F);
    }
  }
  CloudViewOptions o = plain();
  o.elevation_deg = 90;
  o.depth_shading = o.surface_shading = o.edge_shading = false;
  o.point_radius_px = 3;
  o.value_min = 0;
  o.value_max = 1;
  const RgbImage img = render_cloud_view(pts, values, o);
  const Rgb near = color_at(ColorMap::Viridis, 1.0), far = color_at(ColorMap::Viridis, 0.0);
  int n_near = 0, n_far = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width * 3 / 4; ++x) {
      n_near += img.at(x, y) == near;
      n_far += img.at(x, y) == far;
    }
  }
  EXPECT_GT(n_near, 2000);
  EXPECT_GT(n_far, n_near);  // the large square shows around the small one
}

TEST(CloudView, CutAboveRemovesTheCeiling) {
  const auto pts = tube();
  CloudViewOptions o = plain();
  o.elevation_deg = 60;
  o.depth_shading = o.surface_shading = o.edge_shading = false;
  const RgbImage with_roof = render_cloud_view(pts, {}, o);
  o.cut_above = 2.0;
  const RgbImage open = render_cloud_view(pts, {}, o);
  const Rgb c = o.point_color;
  int roof = 0, floor = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      roof += with_roof.at(x, y) == c;
      floor += open.at(x, y) == c;
    }
  }
  EXPECT_GT(roof, 1000);
  EXPECT_GT(floor, 1000);
  EXPECT_NE(roof, floor);
}

TEST(CloudView, RejectsBadInput) {
  const auto pts = tube();
  const std::vector<float> short_values(10, 1.0F);
  EXPECT_THROW(render_cloud_view(pts, short_values, plain()), ConfigError);
  const std::vector<Eigen::Vector3f> nan_only(5, Eigen::Vector3f::Constant(std::nanf("")));
  EXPECT_THROW(render_cloud_view(nan_only, {}, plain()), ConfigError);
  EXPECT_THROW(render_cloud_view({}, {}, plain()), ConfigError);
  CloudViewOptions o = plain();
  o.fov_deg = 0;
  EXPECT_THROW(render_cloud_view(pts, {}, o), ConfigError);
  o = plain();
  o.up = Eigen::Vector3f::Zero();
  EXPECT_THROW(render_cloud_view(pts, {}, o), ConfigError);
  o = plain();
  o.figure.height = 50;
  EXPECT_THROW(render_cloud_view(pts, {}, o), ConfigError);
}
