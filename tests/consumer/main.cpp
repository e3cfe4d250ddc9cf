// Uses the installed SDK the way an integrator would.
#include <cstdio>
#include <omniprof/sensor_model.hpp>

int main() {
  const omniprof::SensorModel model(omniprof::default_sensor_config());
  const double rho = model.range_from_pixel_radius(500.0);
  std::printf("range at 500 px: %.4f m\n", rho);
  return rho > 0.5 && rho < 5.0 ? 0 : 1;
}
