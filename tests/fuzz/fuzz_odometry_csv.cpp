// SPDX-License-Identifier: BSD-3-Clause
// odometry.csv: samples, or a FormatError naming the file and line.
#include <cstddef>
#include <cstdint>

#include "fuzz_file.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/odometry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const omniprof::fuzz::FuzzFile file(data, size, "odometry.csv");
  try {
    (void)omniprof::read_odometry_csv(file.path());
  } catch (const omniprof::Error&) {
  }
  return 0;
}
