// SPDX-License-Identifier: BSD-3-Clause
// Uses the installed SDK the way an integrator would, through the umbrella header.
#include <cstdio>
#include <omniprof/omniprof.hpp>

int main() {
  std::printf("omniprof %s\n", omniprof::version_string);
  const omniprof::SensorModel model(omniprof::default_sensor_config());
  const double rho = model.range_from_pixel_radius(500.0);
  std::printf("range at 500 px: %.4f m\n", rho);
  return rho > 0.5 && rho < 5.0 ? 0 : 1;
}
