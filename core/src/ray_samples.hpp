// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Bilinear samples along one ray of a frame, computed on demand (docs/extraction.md,
// "Rays and samples"); internal to the extractor.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "ray_samples_avx2.hpp"

namespace omniprof::extraction {

// A line's pixels next to its crest keep 60 % of its height (1-sigma >= 1 px); a hot
// pixel's fall to the background: a pixel is backed when a 4-neighbour keeps 30 %.
constexpr int kShareNumerator = 3;
constexpr int kShareDenominator = 10;

// Whether a pixel of value `value` has a 4-neighbour as high as `best` above `base`.
constexpr bool backed_by(int best, int value, int base) {
  return kShareDenominator * (best - base) >= kShareNumerator * (value - base);
}

// Reads one frame of pixel type P; all positions it is given are inside the image.
template <typename P>
struct Pixels {
  const std::uint8_t* data;
  std::ptrdiff_t stride;
  int width;
  int height;

  const P* row(int v) const { return reinterpret_cast<const P*>(data + v * stride); }

  // Bilinear value at (u, v) in the lerp form, so a flat (saturated) patch reads exactly flat.
  float bilinear(float u, float v) const {
    const int x0 = static_cast<int>(u);  // u, v >= 0: truncation is floor
    const int y0 = static_cast<int>(v);
    const float fx = u - static_cast<float>(x0);
    const float fy = v - static_cast<float>(y0);
    const int dx = x0 + 1 < width ? 1 : 0;
    const P* r0 = row(y0);
    const P* r1 = y0 + 1 < height ? row(y0 + 1) : r0;
    const float p00 = r0[x0];
    const float p01 = r0[x0 + dx];
    const float p10 = r1[x0];
    const float p11 = r1[x0 + dx];
    const float top = p00 + fx * (p01 - p00);
    const float bottom = p10 + fx * (p11 - p10);
    return top + fy * (bottom - top);
  }

  // The largest of the (up to four) pixels a bilinear sample at (u, v) reads.
  int support_max(float u, float v) const {
    const int x0 = static_cast<int>(u);
    const int y0 = static_cast<int>(v);
    const int x1 = std::min(x0 + 1, width - 1);
    const int y1 = std::min(y0 + 1, height - 1);
    return std::max({static_cast<int>(row(y0)[x0]), static_cast<int>(row(y0)[x1]),
                     static_cast<int>(row(y1)[x0]), static_cast<int>(row(y1)[x1])});
  }
};

// The samples a ray's buffer holds: disjoint ranges in radial order, as many as a ray has
// groups of candidates (a line, its reflection, a lamp) and a few more.
struct HeldSamples {
  static constexpr int kMost = 6;
  std::array<std::array<int, 2>, kMost + 1> range{};  // one more while merging
  int count = 0;
};

// One ray's samples, computed on demand into ranges of the scratch buffer.
template <typename P>
class RaySamples {
 public:
  RaySamples(const Pixels<P>& px, float* buffer, float cx, float cy, float r_min, float c, float s,
             int k_begin, int k_end)
      : px_(px),
        buf_(buffer),
        cx_(cx),
        cy_(cy),
        r_min_(r_min),
        c_(c),
        s_(s),
        k_begin_(k_begin),
        k_end_(k_end) {
    // u(k) and v(k) are monotonic in k, so the ray's ends bound every sample.
    const auto inside = [&](int k) {
      return u(k) >= 0.0F && v(k) >= 0.0F && u(k) < static_cast<float>(px.width - 1) &&
             v(k) < static_cast<float>(px.height - 1);
    };
    // Offsets into the image are 32-bit in the fast path (half the work of 64-bit ones).
    const auto elements =
        static_cast<std::int64_t>(px.height) * (px.stride / static_cast<std::ptrdiff_t>(sizeof(P)));
    interior_ = k_begin < k_end && inside(k_begin) && inside(k_end - 1) && px.stride % sizeof(P) == 0 &&
                elements <= std::numeric_limits<std::int32_t>::max();
    // The gathers read 8-bit pixels from two bytes before each: every sample below the
    // first row or right of the first two columns.
    const bool below_first_row = v(k_begin) >= 1.0F && v(k_end - 1) >= 1.0F;
    const bool right_of_first_columns = u(k_begin) >= 2.0F && u(k_end - 1) >= 2.0F;
    avx2_ = interior_ && cpu_has_avx2() && (sizeof(P) == 2 || below_first_row || right_of_first_columns);
  }

  int begin() const { return k_begin_; }
  int end() const { return k_end_; }
  bool valid(int k) const { return k >= k_begin_ && k < k_end_; }
  float u(int k) const { return cx_ + (r_min_ + static_cast<float>(k)) * c_; }
  float v(int k) const { return cy_ + (r_min_ + static_cast<float>(k)) * s_; }

  // Makes samples [a, b] (clipped to the ray) available.
  [[gnu::always_inline]] void ensure(int a, int b) {
    a = std::max(a, k_begin_);
    b = std::min(b, k_end_ - 1);
    if (a > b) return;
    for (int i = 0; i < held_.count; ++i) {
      if (held_.range[i][0] <= a && b <= held_.range[i][1]) return;
    }
    extend(a, b);
  }
  float operator[](int k) const { return buf_[k]; }
  // The samples held in the buffer, and a buffer's held samples taken over (the same
  // ray's, kept from an earlier pass).
  const HeldSamples& held() const { return held_; }
  void adopt(const HeldSamples& held) { held_ = held; }

  // When the brightest pixel under sample k is a lone one, not backed (a hot pixel), the
  // held samples it touches are computed as if it had its brightest neighbour's value.
  // Returns whether it was.
  bool mend_lone_pixel(int k, int base) {
    const int x0 = static_cast<int>(u(k));
    const int y0 = static_cast<int>(v(k));
    int pu = x0;
    int pv = y0;
    for (const int y : {y0, std::min(y0 + 1, px_.height - 1)}) {
      for (const int x : {x0, std::min(x0 + 1, px_.width - 1)}) {
        if (px_.row(y)[x] > px_.row(pv)[pu]) {
          pu = x;
          pv = y;
        }
      }
    }
    const auto at = [&](int x, int y) -> int {
      return px_.row(std::clamp(y, 0, px_.height - 1))[std::clamp(x, 0, px_.width - 1)];
    };
    const int value = at(pu, pv);
    const int best = std::max({at(pu - 1, pv), at(pu + 1, pv), at(pu, pv - 1), at(pu, pv + 1)});
    if (backed_by(best, value, base)) return false;
    for (int i = 0; i < held_.count; ++i) {
      for (int j = held_.range[i][0]; j <= held_.range[i][1]; ++j) {
        const float dx = std::abs(u(j) - static_cast<float>(pu));
        const float dy = std::abs(v(j) - static_cast<float>(pv));
        if (dx < 1.0F && dy < 1.0F) buf_[j] += (1.0F - dx) * (1.0F - dy) * static_cast<float>(best - value);
      }
    }
    return true;
  }
  int support_max(int k) const { return px_.support_max(u(k), v(k)); }

 private:
  // Fills what of [a, b] no held range covers and merges the ranges it meets into one; a
  // range beyond the most the buffer tracks is forgotten (the one farthest from [a, b]),
  // and computed again if it is needed again.
  void extend(int a, int b) {
    auto& r = held_.range;
    int first = 0;  // the ranges [first, last) meet [a, b]
    while (first < held_.count && r[first][1] < a - 1) ++first;
    int last = first;
    int k = a;  // the first sample of [a, b] not yet known to be held
    std::array<int, 2> merged{a, b};
    for (; last < held_.count && r[last][0] <= b + 1; ++last) {
      if (r[last][0] > k) fill(k, r[last][0] - 1);
      k = std::max(k, r[last][1] + 1);
      merged = {std::min(merged[0], r[last][0]), std::max(merged[1], r[last][1])};
    }
    if (k <= b) fill(k, b);
    const auto tail = r.begin() + last;
    const auto end = r.begin() + held_.count;
    if (last == first) {
      std::copy_backward(tail, end, end + 1);
    } else {
      std::copy(tail, end, r.begin() + first + 1);
    }
    r[first] = merged;
    held_.count += 1 - (last - first);
    if (held_.count > HeldSamples::kMost) {
      const int end_at = held_.count - 1;
      const bool drop_first =
          first == end_at || (first > 0 && merged[0] - r[0][1] > r[end_at][0] - merged[1]);
      if (drop_first) std::copy(r.begin() + 1, r.begin() + held_.count, r.begin());
      --held_.count;
    }
  }

  // Inlined, as ensure() is: every sample passes through them, and the compiler would
  // otherwise leave them out of line.
  [[gnu::always_inline]] void fill(int a, int b) {
    if (!interior_ || b - a < 16) {  // short stretches (the usual laser line) gain nothing
      for (int k = a; k <= b; ++k) buf_[k] = px_.bilinear(u(k), v(k));
      return;
    }
    fill_interior(a, b);
  }

  void fill_interior(int a, int b) {
    if (avx2_) {
      const int rest = bilinear_avx2(
          px_.row(0), static_cast<std::int32_t>(px_.stride / static_cast<std::ptrdiff_t>(sizeof(P))),
          RayLine{cx_, cy_, r_min_, c_, s_}, a, b, buf_);
      for (int k = rest; k <= b; ++k) buf_[k] = px_.bilinear(u(k), v(k));
      return;
    }
    // Away from the image's last row and column the four pixels are always there: the
    // positions and weights of a chunk are computed in one vectorisable pass, the pixels
    // read in a second. Same arithmetic as Pixels::bilinear, so the same values.
    constexpr int kChunk = 64;
    const std::ptrdiff_t row = px_.stride / static_cast<std::ptrdiff_t>(sizeof(P));
    const P* base = px_.row(0);
    std::array<std::int32_t, kChunk> at;  // written before read: no zeroing per call
    std::array<float, kChunk> fx;
    std::array<float, kChunk> fy;
    for (int k0 = a; k0 <= b; k0 += kChunk) {
      const int n = std::min(kChunk, b - k0 + 1);
      for (int i = 0; i < n; ++i) {
        const float uk = u(k0 + i);
        const float vk = v(k0 + i);
        const int x0 = static_cast<int>(uk);
        const int y0 = static_cast<int>(vk);
        fx[i] = uk - static_cast<float>(x0);
        fy[i] = vk - static_cast<float>(y0);
        at[i] = y0 * static_cast<std::int32_t>(row) + x0;
      }
      for (int i = 0; i < n; ++i) {
        const P* p = base + at[i];
        const float p00 = p[0];
        const float p01 = p[1];
        const float p10 = p[row];
        const float p11 = p[row + 1];
        const float top = p00 + fx[i] * (p01 - p00);
        const float bottom = p10 + fx[i] * (p11 - p10);
        buf_[k0 + i] = top + fy[i] * (bottom - top);
      }
    }
  }

  const Pixels<P>& px_;
  float* buf_;
  float cx_, cy_, r_min_, c_, s_;
  int k_begin_, k_end_;
  bool interior_ = false;  // every sample's four pixels exist
  bool avx2_ = false;      // ... and the AVX2 gathers may read them
  HeldSamples held_;
};

}  // namespace omniprof::extraction
