// SPDX-License-Identifier: BSD-3-Clause
// The core component alone: the sensor model and extraction with nothing but Eigen.
#include <cstdio>
#include <omniprof/core/extractor.hpp>
#include <omniprof/core/sensor_model.hpp>

int main() {
  const omniprof::SensorConfig config = omniprof::default_sensor_config(640, 480);
  const omniprof::SensorModel model(config);
  const double rho = model.range_from_pixel_radius(200.0);
  omniprof::Extractor extractor(config);
  std::printf("range at 200 px: %.4f m, %d rays\n", rho, config.extraction.rays);
  return rho > 0.1 && rho < 10.0 ? 0 : 1;
}
