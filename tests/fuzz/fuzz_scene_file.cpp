// SPDX-License-Identifier: BSD-3-Clause
// Scene files of the virtual sensor, over the corridor scene.
#include <cstddef>
#include <cstdint>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/sim/simulation_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  omniprof::SimulationConfig config = omniprof::default_simulation_config("corridor");
  try {
    omniprof::apply_simulation_json(config, std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const omniprof::Error&) {
  }
  return 0;
}
