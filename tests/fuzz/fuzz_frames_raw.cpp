// SPDX-License-Identifier: BSD-3-Clause
// frames.raw: headers and records; every indexed frame is read back.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fuzz_file.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/raw_frames.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const omniprof::fuzz::FuzzFile file(data, size, "frames.raw");
  try {
    const omniprof::RawFrameReader reader(file.path());
    std::vector<std::uint8_t> pixels;
    for (std::size_t k = 0; k < reader.size(); ++k) {
      pixels.resize(reader.records()[k].payload_size);
      reader.read_pixels(k, pixels.data());
    }
  } catch (const omniprof::Error&) {
  }
  return 0;
}
