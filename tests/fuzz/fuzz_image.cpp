// SPDX-License-Identifier: BSD-3-Clause
// Frame images: PGM, PNG, TIFF (first byte picks the extension).
#include <cstddef>
#include <cstdint>

#include "fuzz_file.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/image_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const names[] = {"frame.pgm", "frame.png", "frame.tiff"};
  const omniprof::fuzz::FuzzFile file(data + 1, size - 1, names[data[0] % 3]);
  try {
    (void)omniprof::read_image(file.path());
  } catch (const omniprof::Error&) {
  }
  return 0;
}
