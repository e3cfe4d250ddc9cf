// SPDX-License-Identifier: BSD-3-Clause
// Eq. 6 written once on the scalar type: the double instantiation (SensorModel) and the
// ceres::Jet one (the calibration cost) agree in value, and the Jet's derivatives with
// respect to r, a and b match central finite differences of the double one.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "omniprof/core/range_equation.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

using J = ceres::Jet<double, 3>;  // d/dr, d/da, d/db

// Central difference of eq. 6 in double along one argument.
double central_difference(int which, double r, double a, double b) {
  const double x[3] = {r, a, b};
  const double h = 1e-6 * std::abs(x[which]);
  double plus[3] = {r, a, b}, minus[3] = {r, a, b};
  plus[which] += h;
  minus[which] -= h;
  return (range_from_radius(plus[0], plus[1], plus[2]) - range_from_radius(minus[0], minus[1], minus[2])) /
         (2 * h);
}

TEST(RangeEquation, JetValueAndDerivativesMatchDoubleAndFiniteDifferences) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> focal(0.003, 0.008), baseline(0.3, 1.2), fraction(0.01, 0.9);
  for (int i = 0; i < 200; ++i) {
    const double a = 0.25 / focal(rng);
    const double b = baseline(rng);
    const double r = fraction(rng) / (2 * a);  // inside the domain 2ar < 1
    const J rj(r, 0), aj(a, 1), bj(b, 2);
    const J rho = range_from_radius(rj, aj, bj);
    const double value = range_from_radius(r, a, b);
    ASSERT_DOUBLE_EQ(rho.a, value);
    for (int k = 0; k < 3; ++k) {
      const double fd = central_difference(k, r, a, b);
      EXPECT_NEAR(rho.v[k], fd, 1e-6 * std::abs(fd) + 1e-9) << "argument " << k << " at r=" << r;
    }
  }
}

TEST(RangeEquation, SensorModelUsesIt) {
  const SensorConfig c = default_sensor_config();
  const SensorModel model(c);
  const J r(0.3 * model.singular_radius(), 0);
  const J rho = range_from_radius(r, J(model.curvature()), J(c.baseline));
  EXPECT_DOUBLE_EQ(model.range_from_radius(r.a), rho.a);
  // The model's closed-form derivative is the Jet's.
  EXPECT_NEAR(model.range_derivative(r.a), rho.v[0], 1e-12 * rho.v[0]);
}

TEST(RangeEquation, RangeOverRadiusIsTheGainAtTheCentre) {
  // At r = 0 the factor is 1 + 4ab: the slope eq. 6 starts with, where rho / r has no atan2.
  EXPECT_DOUBLE_EQ(range_over_radius(0.0, 50.0, 0.7), 1 + 4 * 50.0 * 0.7);
  EXPECT_DOUBLE_EQ(range_from_radius(0.0, 50.0, 0.7), 0.0);
}

}  // namespace
}  // namespace omniprof
