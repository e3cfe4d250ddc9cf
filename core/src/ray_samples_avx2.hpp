// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Bilinear samples along a ray, eight at a time with AVX2 gathers (docs/extraction.md,
// "Rays and samples"); internal to the extractor, used where the CPU has AVX2.
#include <cstdint>

namespace omniprof::extraction {

// Sample k of a ray lies at (cx + (r_min + k) c, cy + (r_min + k) s).
struct RayLine {
  float cx = 0;
  float cy = 0;
  float r_min = 0;
  float c = 0;
  float s = 0;
};

// Whether this CPU runs bilinear_avx2 (checked once).
bool cpu_has_avx2();

// out[k] for k in [a, b], eight at a time, with the same arithmetic as Pixels::bilinear, so
// the same values; returns the first k not computed (fewer than eight are left). The
// caller guarantees for every sample: its four pixels are in the image, its offset
// y0 * row + x0 fits 32 bits, and (8-bit pixels) the two bytes before it are in the image too.
int bilinear_avx2(const std::uint8_t* image, std::int32_t row, const RayLine& ray, int a, int b, float* out);
int bilinear_avx2(const std::uint16_t* image, std::int32_t row, const RayLine& ray, int a, int b, float* out);

}  // namespace omniprof::extraction
