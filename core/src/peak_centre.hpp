// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The centre of one peak along a ray (docs/extraction.md, "The estimator"): a window as
// wide as the line itself, symmetric about the estimate, over the samples minus a
// straight background through the samples just outside it; internal to the extractor.
#include <algorithm>
#include <cmath>

#include "omniprof/core/profile.hpp"
#include "ray_samples.hpp"

namespace omniprof::extraction {

// Samples a Gaussian line of 1-sigma s holds within +-kWindowSigmas s: 99 %, and the
// truncation is symmetric about the estimate, so it costs no bias.
constexpr double kWindowSigmas = 2.5;
constexpr double kFwhmPerSigma = 2.3548;
// The estimator's own error, pixels: bilinear sampling and the window's discrete edges
// leave about this much on noise-free lines (docs/extraction.md, "Uncertainty"); it bounds
// Peak::sigma from below.
constexpr double kEstimatorFloor = 0.02;

// Candidate peak: samples above the background estimate by more than the threshold.
struct Run {
  int first = 0;
  int last = 0;
  float max = 0;      // highest sample
  float height = 0;   // highest sample above the local background
  int max_first = 0;  // the first plateau of the maximum
  int max_last = 0;
  float position = 0;  // rough centre, samples (the top's middle)
  float base = 0;      // local_background at the top's middle
};

struct MeasureParams {
  int max_width = 32;
  double noise_sigma = 2;
  int background_samples = 6;
  int background_window = 16;  // samples each side of a sample whose minimum is its background
  int max_value = 255;
  float r_min = 0;
};

// The background under sample k: the larger of the minima over the w samples to each side.
// A ramp or a wide patch is its own background; a feature narrower than w stands out of it.
template <typename P>
float local_background(RaySamples<P>& ray, int k, int w) {
  ray.ensure(k - w, k + w);
  float left = ray[k];
  float right = ray[k];
  for (int j = 1; j <= w; ++j) {
    if (ray.valid(k - j)) left = std::min(left, ray[k - j]);
    if (ray.valid(k + j)) right = std::min(right, ray[k + j]);
  }
  return std::max(left, right);
}

// Where the samples fall through `level` going from `from` in direction `dir`, interpolated.
template <typename P>
double crossing(const RaySamples<P>& ray, int from, int dir, double level, int limit) {
  int k = from;
  while (ray.valid(k + dir) && std::abs(k + dir - from) <= limit && ray[k + dir] > level) k += dir;
  if (!ray.valid(k + dir) || std::abs(k + dir - from) > limit) return k;
  const double a = ray[k];
  const double b = ray[k + dir];
  return a > b ? k + dir * (a - level) / (a - b) : k;  // a flat top at the level: no crossing between
}

// Sums of one fixed-point step over the window [c - h, c + h].
struct WindowSums {
  double m0 = 0;           // sum of w (I - B)
  double centroid = 0;     // sum of w (I - B) k / m0
  double spread = 0;       // sum of w^2 (k - c)^2: noise propagation
  double moment = 0;       // sum of w (k - c)^2: background slope propagation
  double background = 0;   // B at c
  double noise = 0;        // rms of the background samples about their side means
  double slope_sigma = 0;  // uncertainty of the background's slope per unit noise
};

// A straight background through the means of the nb samples either side of the window
// [ka, kb]: unbiased on a gradient. With it, the sums over the window's inner samples
// (weight 1 whatever c): a step that keeps the window's samples adds only its two edges.
struct BackgroundFit {
  int ka = 0;
  int kb = -1;  // kb < ka: not fitted yet
  double offset = 0;
  double slope = 0;
  double noise = 0;        // rms of the background samples about their side means
  double slope_sigma = 0;  // uncertainty of the slope per unit noise
  // Inner samples [i0, i1], positions j = k - ka: their count, sum j, sum j^2, and
  // sum (I - B) and sum (I - B) j.
  int i0 = 0;
  int i1 = -1;
  double n = 0;
  double sj = 0;
  double sjj = 0;
  double m0 = 0;
  double m1 = 0;
};

// floor and ceil of a finite x within the int range: one conversion and a compare, where
// std::floor and std::ceil without SSE4.1 (the baseline x86-64 code) take about 20 instructions.
inline int floor_to_int(double x) {
  const int i = static_cast<int>(x);  // truncates toward zero
  return static_cast<double>(i) > x ? i - 1 : i;
}
inline int ceil_to_int(double x) {
  const int i = static_cast<int>(x);
  return static_cast<double>(i) < x ? i + 1 : i;
}

// Sum of the integers [a, b] and of their squares (0 <= a <= b + 1).
inline double sum_of(int a, int b) { return 0.5 * (b - a + 1) * (a + b); }
inline double sum_of_squares(int a, int b) {
  const auto upto = [](double x) { return x * (x + 1) * (2 * x + 1) / 6; };  // 0^2 + ... + x^2
  return upto(b) - upto(a - 1);
}

// Sums of the samples [a, b] and of their squares (none when a > b).
template <typename P>
void side_sums(const RaySamples<P>& ray, int a, int b, double& sum, double& squares) {
  for (int k = a; k <= b; ++k) {
    sum += ray[k];
    squares += static_cast<double>(ray[k]) * ray[k];
  }
}

template <typename P>
bool fit_background(RaySamples<P>& ray, int ka, int kb, int nb, BackgroundFit& fit) {
  ray.ensure(ka - nb, kb + nb);
  const int l0 = std::max(ka - nb, ray.begin());
  const int l1 = std::min(ka - 1, ray.end() - 1);
  const int r0 = std::max(kb + 1, ray.begin());
  const int r1 = std::min(kb + nb, ray.end() - 1);
  const int nl = std::max(l1 - l0 + 1, 0);
  const int nr = std::max(r1 - r0 + 1, 0);
  if (nl + nr == 0) return false;
  double sl = 0, sr = 0, ql = 0, qr = 0;
  side_sums(ray, l0, l1, sl, ql);
  side_sums(ray, r0, r1, sr, qr);
  fit = {ka, kb};
  fit.offset = (sl + sr) / (nl + nr);
  const double ml = nl > 0 ? sl / nl : 0;  // the sides' means and mean positions
  const double mr = nr > 0 ? sr / nr : 0;
  if (nl > 0 && nr > 0) {
    const double run = 0.5 * (r0 + r1) - 0.5 * (l0 + l1);
    fit.slope = (mr - ml) / run;
    fit.offset = ml - fit.slope * 0.5 * (l0 + l1);
    fit.slope_sigma = std::sqrt(1.0 / nl + 1.0 / nr) / run;
  }
  const double ss = (ql - sl * ml) + (qr - sr * mr);
  const int dof = nl + nr - (nl > 0 ? 1 : 0) - (nr > 0 ? 1 : 0);
  fit.noise = dof > 0 ? std::sqrt(std::max(ss, 0.0) / dof) : 0.0;

  fit.i0 = std::max(ka + 1, ray.begin());
  fit.i1 = std::min(kb - 1, ray.end() - 1);
  if (fit.i0 > fit.i1) return true;
  double sx = 0, sxj = 0;
  for (int k = fit.i0; k <= fit.i1; ++k) {
    sx += ray[k];
    sxj += static_cast<double>(ray[k]) * (k - ka);
  }
  fit.n = fit.i1 - fit.i0 + 1;
  fit.sj = sum_of(fit.i0 - ka, fit.i1 - ka);
  fit.sjj = sum_of_squares(fit.i0 - ka, fit.i1 - ka);
  const double b0 = fit.offset + fit.slope * ka;  // the background at ka
  fit.m0 = sx - fit.n * b0 - fit.slope * fit.sj;
  fit.m1 = sxj - b0 * fit.sj - fit.slope * fit.sjj;
  return true;
}

// One fixed-point step's sums over the window [c - h, c + h]; the background is refitted
// only when the window's samples change (most steps move c by a fraction of a sample).
template <typename P>
bool window_sums(RaySamples<P>& ray, double c, double h, int nb, BackgroundFit& fit, WindowSums& out) {
  const double a = c - h;
  const double b = c + h;
  // h >= 1.5: ka + 1 < kb, and every sample between them lies wholly inside.
  const int ka = ceil_to_int(a - 0.5);
  const int kb = floor_to_int(b + 0.5);
  if ((ka != fit.ka || kb != fit.kb) && !fit_background(ray, ka, kb, nb, fit)) return false;
  const double cj = c - ka;
  double m0 = fit.m0;
  double m1 = fit.m1;
  out.moment = fit.sjj - 2 * cj * fit.sj + cj * cj * fit.n;
  out.spread = out.moment;
  // The edge samples count with the fraction of their 1-px cell inside the window.
  const auto edge = [&](int k, double w) {
    if (!ray.valid(k) || w <= 0) return;
    const double value = w * (ray[k] - (fit.offset + fit.slope * k));
    m0 += value;
    m1 += value * (k - ka);
    out.spread += w * w * (k - c) * (k - c);
    out.moment += w * (k - c) * (k - c);
  };
  edge(ka, std::min(b, ka + 0.5) - a);
  edge(kb, b - std::max(a, kb - 0.5));
  out.m0 = m0;
  out.centroid = ka + m1 / m0;
  out.noise = fit.noise;
  out.slope_sigma = fit.slope_sigma;
  out.background = fit.offset + fit.slope * c;
  return m0 > 0;
}

// The start point: the middle of a flat top, or the vertex of the parabola through the top three.
template <typename P>
double top_of(const RaySamples<P>& ray, const Run& run) {
  double p = 0.5 * (run.max_first + run.max_last);
  if (run.max_first == run.max_last && ray.valid(run.max_first - 1) && ray.valid(run.max_first + 1)) {
    const double y0 = ray[run.max_first - 1];
    const double y1 = ray[run.max_first];
    const double y2 = ray[run.max_first + 1];
    const double curvature = y0 - 2 * y1 + y2;
    if (curvature < 0) p += std::clamp(0.5 * (y0 - y2) / curvature, -0.5, 0.5);
  }
  return p;
}

// A hot pixel on the line would pass for its crest (and make the window as narrow as
// itself): mended, the crest is sought again among the run's samples. Rare, so kept out
// of the extractor's code.
template <typename P>
[[gnu::noinline]] bool mend_hot_crest(RaySamples<P>& ray, const Run& found, Run& run) {
  if (!ray.mend_lone_pixel(found.max_first, static_cast<int>(std::floor(found.base)))) return false;
  run = found;
  run.max = ray[run.first];
  run.max_first = run.max_last = run.first;
  for (int k = run.first + 1; k <= run.last; ++k) {
    if (ray[k] > run.max) {
      run.max = ray[k];
      run.max_first = run.max_last = k;
    } else if (ray[k] == run.max && run.max_last == k - 1) {
      run.max_last = k;
    }
  }
  return true;
}

// A crest narrower than any line's (the samples either side below half its height, where
// a line's keep 60 % of it) may be a hot pixel's: true when it was, with the run mended.
template <typename P>
bool hot_crest(RaySamples<P>& ray, const Run& found, Run& mended) {
  // The run may lie outside the samples held (an earlier group of a ray whose samples were
  // kept): those a pixel next to the crest touches are made held first.
  ray.ensure(found.first - 2, found.last + 2);
  const float half = found.base + 0.5F * (found.max - found.base);
  return ray[found.max_first - 1] < half && ray[found.max_last + 1] < half &&
         mend_hot_crest(ray, found, mended);
}

template <typename P>
bool measure(RaySamples<P>& ray, const Run& run, const MeasureParams& opt, Peak& peak) {
  const int w = opt.background_window;
  // Nothing above the background (a top in saturation as high as what is around it, or a
  // hot pixel's crest once mended) is no peak: its half height would be its top.
  if (!(run.max > run.base)) return false;
  ray.ensure(run.first - w, run.last + w);
  const double base = run.base;
  // The window comes from the line's own width: its full width at half height.
  const double half = base + 0.5 * (run.max - base);
  const double xl = crossing(ray, run.max_first, -1, half, w);
  const double xr = crossing(ray, run.max_last, +1, half, w);
  const double h = std::clamp(kWindowSigmas * (xr - xl) / kFwhmPerSigma, 1.5, 0.5 * opt.max_width);
  const double p = top_of(ray, run);
  const int nb = opt.background_samples;

  // The map contracts linearly near its fixed point, so after two steps Aitken's
  // extrapolation lands on it; further plain steps only where that is not yet within 1e-3 px.
  WindowSums sums;
  BackgroundFit fit;
  const auto step = [&](double c, double& next) {
    if (!window_sums(ray, c, h, nb, fit, sums)) return false;
    next = std::clamp(sums.centroid, p - h, p + h);
    return true;
  };
  double c0 = p;
  double c1 = 0;
  double c2 = 0;
  if (!step(c0, c1) || !step(c1, c2)) return false;
  double c = c2;
  for (int iter = 0; iter < 4 && std::abs(c2 - c1) >= 1e-3; ++iter) {
    const double d1 = c1 - c0;
    const double d2 = c2 - c1;
    const double g = d1 != 0 ? d2 / d1 : 0.0;
    if (g > -0.8 && g < 0.8) {
      c = std::clamp(c2 + d2 * g / (1 - g), p - h, p + h);
      break;
    }
    c0 = c1;
    c1 = c2;
    if (!step(c1, c2)) return false;
    c = c2;
  }
  // Noise: the configured floor, or what the background samples show when it is more.
  const double s = std::max(opt.noise_sigma, 2.5 * sums.noise);
  const double from_noise = s * std::sqrt(sums.spread) / sums.m0;
  const double from_slope = s * sums.slope_sigma * sums.moment / sums.m0;
  peak.radius = opt.r_min + c;
  peak.intensity = static_cast<float>(run.max - sums.background);
  peak.width = static_cast<float>(2 * h);
  peak.sum = static_cast<float>(sums.m0);
  peak.sigma = static_cast<float>(
      std::sqrt(from_noise * from_noise + from_slope * from_slope + kEstimatorFloor * kEstimatorFloor));
  peak.saturated =
      ray.support_max(run.max_first) >= opt.max_value || ray.support_max(run.max_last) >= opt.max_value;
  return true;
}

}  // namespace omniprof::extraction
