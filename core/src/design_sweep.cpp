// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/design_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

std::vector<double> linspace(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * i / (n - 1);
  return v;
}

void check_range(double lo, double hi, const char* key) {
  if (!(lo > 0) || !(hi > lo) || !std::isfinite(hi)) {
    throw ConfigError(key, "the sweep range must be positive and increasing");
  }
}

}  // namespace

DesignSweep sweep_design(const DesignSpec& spec, const SweepOptions& o) {
  if (o.curvature_steps < 2 || o.baseline_steps < 2 || o.theta_steps < 2) {
    throw ConfigError("sweep", "every grid needs at least two steps");
  }
  for (const auto& [key, steps] :
       {std::pair{"curvature_steps", o.curvature_steps}, std::pair{"baseline_steps", o.baseline_steps},
        std::pair{"theta_steps", o.theta_steps}}) {
    if (steps > kMaxSweepSteps) {
      throw ConfigError(key, std::to_string(steps) + " steps is more than the " +
                                 std::to_string(kMaxSweepSteps) + " a sweep takes");
    }
  }
  if (static_cast<long long>(o.curvature_steps) * o.baseline_steps > kMaxSweepNodes) {
    throw ConfigError("curvature_steps", "a " + std::to_string(o.curvature_steps) + " x " +
                                             std::to_string(o.baseline_steps) + " grid is more than the " +
                                             std::to_string(kMaxSweepNodes) + " nodes a sweep takes");
  }
  DesignSweep s;
  s.spec = spec;
  s.design = compute_design(spec);
  const double a = s.design.curvature, b = s.design.baseline;
  // The paper's window, stretched so that the design point is never on its edge.
  const double a_lo = o.curvature_min.value_or(std::min(10.0, a / 1.5));
  const double a_hi = o.curvature_max.value_or(std::max(100.0, a * 1.5));
  const double b_lo = o.baseline_min.value_or(std::min(0.2, b / 1.5));
  const double b_hi = o.baseline_max.value_or(std::max(1.3, b * 1.5));
  check_range(a_lo, a_hi, "curvature");
  check_range(b_lo, b_hi, "baseline");
  s.curvature = linspace(a_lo, a_hi, o.curvature_steps);
  s.baseline = linspace(b_lo, b_hi, o.baseline_steps);
  s.max_range_error.resize(s.curvature.size() * s.baseline.size());
  for (std::size_t ib = 0; ib < s.baseline.size(); ++ib) {
    if (o.check_interrupt) o.check_interrupt();
    for (std::size_t ia = 0; ia < s.curvature.size(); ++ia) {
      const auto e = max_range_error_for(spec, s.curvature[ia], s.baseline[ib]);
      s.max_range_error[ib * s.curvature.size() + ia] = e.value_or(std::numeric_limits<double>::quiet_NaN());
    }
  }

  const SensorModel model(sensor_config_for(spec, a, b));
  const double r = model.radius_from_range(spec.max_range);
  s.theta_deg = linspace(0.0, 360.0, o.theta_steps);
  s.angle_error_deg.reserve(s.theta_deg.size());
  for (double t : s.theta_deg) {
    s.angle_error_deg.push_back(model.quantization_angle_error(r, t * std::numbers::pi / 180.0) * 180.0 /
                                std::numbers::pi);
  }
  return s;
}

}  // namespace omniprof
