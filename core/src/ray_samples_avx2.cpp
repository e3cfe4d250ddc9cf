// SPDX-License-Identifier: BSD-3-Clause
#include "ray_samples_avx2.hpp"

#include <immintrin.h>

namespace omniprof::extraction {
namespace {

// The two pixels at offset `at` and `at + 1` of a row, from one 32-bit gather: for 8-bit
// pixels the word starts two bytes early (so it ends on the second pixel), for 16-bit
// pixels it is the pair.
template <typename P>
[[gnu::target("avx2")]] void pair(const P* image, __m256i at, __m256& first, __m256& second) {
  if constexpr (sizeof(P) == 1) {
    const __m256i early = _mm256_sub_epi32(at, _mm256_set1_epi32(2));
    const __m256i word = _mm256_i32gather_epi32(reinterpret_cast<const int*>(image), early, 1);
    first = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(word, 16), _mm256_set1_epi32(0xFF)));
    second = _mm256_cvtepi32_ps(_mm256_srli_epi32(word, 24));
  } else {
    const __m256i word = _mm256_i32gather_epi32(reinterpret_cast<const int*>(image), at, 2);
    first = _mm256_cvtepi32_ps(_mm256_and_si256(word, _mm256_set1_epi32(0xFFFF)));
    second = _mm256_cvtepi32_ps(_mm256_srli_epi32(word, 16));
  }
}

// One sample with the scalar arithmetic (the tail of a stretch).
template <typename P>
[[gnu::target("avx2")]] float one(const P* image, std::int32_t row, const RayLine& ray, int k) {
  const float u = ray.cx + (ray.r_min + static_cast<float>(k)) * ray.c;
  const float v = ray.cy + (ray.r_min + static_cast<float>(k)) * ray.s;
  const int x0 = static_cast<int>(u);
  const int y0 = static_cast<int>(v);
  const float fx = u - static_cast<float>(x0);
  const float fy = v - static_cast<float>(y0);
  const P* p = image + (y0 * row + x0);
  const float p00 = p[0];
  const float p01 = p[1];
  const float p10 = p[row];
  const float p11 = p[row + 1];
  const float top = p00 + fx * (p01 - p00);
  const float bottom = p10 + fx * (p11 - p10);
  return top + fy * (bottom - top);
}

// Separate multiplies and adds, never fused: the values equal the scalar path's.
template <typename P>
[[gnu::target("avx2")]] void samples(const P* image, std::int32_t row, const RayLine& ray, int a, int b,
                                     float* out) {
  const __m256 cx = _mm256_set1_ps(ray.cx);
  const __m256 cy = _mm256_set1_ps(ray.cy);
  const __m256 r_min = _mm256_set1_ps(ray.r_min);
  const __m256 c = _mm256_set1_ps(ray.c);
  const __m256 s = _mm256_set1_ps(ray.s);
  const __m256i rows = _mm256_set1_epi32(row);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int k = a;
  for (; k + 7 <= b; k += 8) {
    const __m256 r = _mm256_add_ps(r_min, _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(k), lanes)));
    const __m256 u = _mm256_add_ps(cx, _mm256_mul_ps(r, c));
    const __m256 v = _mm256_add_ps(cy, _mm256_mul_ps(r, s));
    const __m256i x0 = _mm256_cvttps_epi32(u);
    const __m256i y0 = _mm256_cvttps_epi32(v);
    const __m256 fx = _mm256_sub_ps(u, _mm256_cvtepi32_ps(x0));
    const __m256 fy = _mm256_sub_ps(v, _mm256_cvtepi32_ps(y0));
    const __m256i at = _mm256_add_epi32(_mm256_mullo_epi32(y0, rows), x0);
    __m256 p00, p01, p10, p11;
    pair(image, at, p00, p01);
    pair(image, _mm256_add_epi32(at, rows), p10, p11);
    const __m256 top = _mm256_add_ps(p00, _mm256_mul_ps(fx, _mm256_sub_ps(p01, p00)));
    const __m256 bottom = _mm256_add_ps(p10, _mm256_mul_ps(fx, _mm256_sub_ps(p11, p10)));
    _mm256_storeu_ps(out + k, _mm256_add_ps(top, _mm256_mul_ps(fy, _mm256_sub_ps(bottom, top))));
  }
  for (; k <= b; ++k) out[k] = one(image, row, ray, k);
}

}  // namespace

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2") != 0;
  return has;
}

void bilinear_avx2(const std::uint8_t* image, std::int32_t row, const RayLine& ray, int a, int b,
                   float* out) {
  samples(image, row, ray, a, b, out);
}

void bilinear_avx2(const std::uint16_t* image, std::int32_t row, const RayLine& ray, int a, int b,
                   float* out) {
  samples(image, row, ray, a, b, out);
}

}  // namespace omniprof::extraction
