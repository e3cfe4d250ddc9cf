// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include "omniprof/plot/plot.hpp"
#include "plot_canvas.hpp"

namespace omniprof {

double nice_step(double lo, double hi, int target) {
  const double span = std::abs(hi - lo);
  if (!(span > 0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, target - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double n = raw / mag;
  const double m = n < 1.5 ? 1.0 : n < 3.0 ? 2.0 : n < 7.0 ? 5.0 : 10.0;
  return m * mag;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  return plot_detail::linear_ticks(lo, hi, nice_step(lo, hi, target), target).values;
}

}  // namespace omniprof
