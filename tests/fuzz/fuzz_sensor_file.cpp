// SPDX-License-Identifier: BSD-3-Clause
// The sensor file parser (JSON and YAML): any text is a SensorConfig or an omniprof::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/sensor_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const omniprof::SensorConfig config = omniprof::parse_sensor_config(text, "fuzz");
    // What parses must serialise and parse back.
    (void)omniprof::parse_sensor_config(omniprof::to_json(config), "fuzz round trip");
  } catch (const omniprof::Error&) {
  }
  return 0;
}
