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

// Separate multiplies and adds, never fused: the values equal the scalar path's.
template <typename P>
[[gnu::target("avx2")]] int samples(const P* image, std::int32_t row, const RayLine& ray, int a, int b,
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
  return k;
}

}  // namespace

bool cpu_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2") != 0;
  return has;
}

int bilinear_avx2(const std::uint8_t* image, std::int32_t row, const RayLine& ray, int a, int b, float* out) {
  return samples(image, row, ray, a, b, out);
}

int bilinear_avx2(const std::uint16_t* image, std::int32_t row, const RayLine& ray, int a, int b,
                  float* out) {
  return samples(image, row, ray, a, b, out);
}

}  // namespace omniprof::extraction
