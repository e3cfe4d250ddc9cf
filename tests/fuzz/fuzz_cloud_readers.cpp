// SPDX-License-Identifier: BSD-3-Clause
// The PLY, PCD and OBJ readers; the first byte picks the format.
#include <cstddef>
#include <cstdint>

#include "fuzz_file.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/cloud_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const names[] = {"cloud.ply", "cloud.pcd", "cloud.obj"};
  const omniprof::fuzz::FuzzFile file(data + 1, size - 1, names[data[0] % 3]);
  try {
    (void)omniprof::read_cloud(file.path());
  } catch (const omniprof::Error&) {
  }
  return 0;
}
