// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "omniprof/core/pose.hpp"

using namespace omniprof;

TEST(Pose, InterpolatesPositionLinearlyAndRotationBySlerp) {
  const PoseSample a{0, {0, 0, 0}, Eigen::Quaterniond::Identity()};
  const PoseSample b{
      1000, {2, 4, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()))};
  const std::vector<PoseSample> samples{a, b};
  const auto mid = pose_at(samples, 250);
  ASSERT_TRUE(mid.has_value());
  EXPECT_TRUE(mid->translation().isApprox(Eigen::Vector3d(0.5, 1.0, 0)));
  const Eigen::AngleAxisd aa(mid->linear());
  EXPECT_NEAR(aa.angle(), std::numbers::pi / 8, 1e-12);
  EXPECT_TRUE(pose_at(samples, 1000)->isApprox(b.transform()));
  EXPECT_TRUE(pose_at(samples, 0)->isApprox(a.transform()));
}

TEST(Pose, NeverExtrapolates) {
  const std::vector<PoseSample> samples{{100, {}, {}}, {200, {}, {}}};
  EXPECT_FALSE(pose_at(samples, 99).has_value());
  EXPECT_FALSE(pose_at(samples, 201).has_value());
  EXPECT_FALSE(pose_at(std::span<const PoseSample>{}, 0).has_value());
}

TEST(Pose, AntipodalQuaternionsTakeTheShortArc) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const PoseSample a{0, {}, q};
  const PoseSample b{10, {}, Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z())};
  const auto t = interpolate(a, b, 5);
  EXPECT_TRUE(t.linear().isApprox(q.toRotationMatrix(), 1e-12));
}
