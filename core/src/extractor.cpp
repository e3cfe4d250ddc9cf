// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/extractor.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

// A bilinear sample at distance < sqrt(2) from a pixel is the only kind that pixel can
// lift above the threshold; 1.5 leaves room for float rounding.
constexpr float kReach = 1.5F;
// Pixels this close to the centre may touch any ray.
constexpr float kNearCentre = 3.0F;
// Columns per block of the candidate scan.
constexpr int kBlock = 32;
// Columns the scan clears with one vectorised max when they are dark, as most are.
constexpr int kDarkBlock = 8 * kBlock;
// Worst error of fast_atan2 (about 1e-5 rad) with a wide margin.
constexpr float kAtanSlack = 1e-3F;

// atan2 to about 1e-5 rad (minimax polynomial on [0, 1] and octant folding): the scan
// only needs a conservative ray range, and std::atan2 would dominate its cost.
float fast_atan2(float y, float x) {
  const float ax = std::abs(x);
  const float ay = std::abs(y);
  const float mx = std::max(ax, ay);
  if (mx == 0.0F) return 0.0F;
  const float z = std::min(ax, ay) / mx;
  const float z2 = z * z;
  float a = z * (0.9998660F + z2 * (-0.3302995F + z2 * (0.1801410F + z2 * (-0.0851330F + z2 * 0.0208351F))));
  if (ay > ax) a = std::numbers::pi_v<float> / 2 - a;
  if (x < 0) a = std::numbers::pi_v<float> - a;
  return y < 0 ? -a : a;
}

// The rays and radii a horizontal run of pixels [ua, ub] on one row can influence.
struct Reach {
  float r_lo = 0;
  float r_hi = 0;
  std::int64_t j_lo = 0;  // ray indices, unwrapped (may be < 0 or >= N)
  std::int64_t j_hi = 0;
  bool all_rays = false;
};

Reach reach_of_run(float dxa, float dxb, float dy, int rays) {
  Reach out;
  const float far2 = std::max(dxa * dxa, dxb * dxb);
  const float near2 = (dxa <= 0.0F && dxb >= 0.0F) ? 0.0F : std::min(dxa * dxa, dxb * dxb);
  const float r_near = std::sqrt(near2 + dy * dy);
  out.r_lo = r_near - kReach;
  out.r_hi = std::sqrt(far2 + dy * dy) + kReach;
  if (r_near < kNearCentre) {
    out.all_rays = true;
    return out;
  }
  // A horizontal run that misses the centre spans less than pi without wrapping.
  const float ta = fast_atan2(dy, dxa);
  const float tb = fast_atan2(dy, dxb);
  // asin(x) <= x (1 + x^2 / 5) for x <= 1/2, which r_near >= 3 guarantees.
  const float x = kReach / r_near;
  const float delta = x * (1.0F + 0.2F * x * x) + kAtanSlack;
  const float scale = static_cast<float>(rays) / (2.0F * std::numbers::pi_v<float>);
  out.j_lo = static_cast<std::int64_t>(std::floor((std::min(ta, tb) - delta) * scale));
  out.j_hi = static_cast<std::int64_t>(std::ceil((std::max(ta, tb) + delta) * scale));
  return out;
}

// Largest of N pixels; a fixed trip count the compiler turns into packed max instructions.
template <typename P, int N>
P block_max(const P* p) {
  P m = 0;
  for (int k = 0; k < N; ++k) m = std::max(m, p[k]);
  return m;
}

template <typename P>
P range_max(const P* begin, const P* end) {
  P m = 0;
  for (const P* p = begin; p < end; ++p) m = std::max(m, *p);
  return m;
}

// Per-thread scratch: grows to the largest configuration seen, then never allocates.
struct Scratch {
  std::vector<std::uint64_t> bins;  // per in-fan ray: radial bins that may exceed the threshold
  std::vector<float> lo;            // per in-fan ray: the nearest and farthest such sample
  std::vector<float> hi;
  std::vector<float> samples;
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

PeakSelection parse_peak_selection(const std::string& name) {
  if (name == "strongest") return PeakSelection::Strongest;
  if (name == "nearest") return PeakSelection::Nearest;
  if (name == "farthest") return PeakSelection::Farthest;
  throw ConfigError("selection", "'" + name + "' is not one of strongest, nearest, farthest");
}

Extractor::Extractor(const SensorConfig& sensor, ExtractorOptions options)
    : sensor_(sensor), options_(options) {
  const SensorModel model(sensor_);  // validates the sensor file
  if (options_.max_width < 2 || options_.max_width > 4096) {
    throw ConfigError("max_width", "must be between 2 and 4096 pixels");
  }
  if (!std::isfinite(options_.noise_sigma) || options_.noise_sigma < 0) {
    throw ConfigError("noise_sigma", "must be a non-negative number");
  }
  if (options_.min_separation < 1) throw ConfigError("min_separation", "must be at least 1 sample");
  if (options_.background_samples < 1 || options_.background_samples > 64) {
    throw ConfigError("background_samples", "must be between 1 and 64");
  }

  const int width = sensor_.camera.width;
  const int height = sensor_.camera.height;
  const double cx = sensor_.center.x();
  const double cy = sensor_.center.y();
  const auto& ex = sensor_.extraction;
  rays_total_ = ex.rays;

  // Nothing lies beyond the farthest image corner: that bounds the samples per ray.
  const double corner =
      std::max(std::hypot(std::max(cx, width - 1 - cx), std::max(cy, height - 1 - cy)), 0.0) + 2;
  const double r_top = std::min(ex.r_max, ex.r_min + corner);
  samples_ = r_top >= ex.r_min ? static_cast<int>(std::floor(r_top - ex.r_min)) + 1 : 0;

  bin_samples_ = std::max(1, (samples_ + 63) / 64);
  slot_.assign(static_cast<std::size_t>(rays_total_), -1);
  for (int i = 0; i < rays_total_; ++i) {
    const double phi = model.ray_angle(i);
    if (!model.in_fan(phi)) continue;
    RayGeometry g;
    g.cos_phi = static_cast<float>(std::cos(phi));
    g.sin_phi = static_cast<float>(std::sin(phi));
    // The in-image samples of a straight ray form one interval; find its ends with the
    // very arithmetic extract() uses, so the bounds hold bit for bit.
    g.k_begin = g.k_end = 0;
    bool seen = false;
    for (int k = 0; k < samples_; ++k) {
      const float r = static_cast<float>(ex.r_min) + static_cast<float>(k);
      const float u = static_cast<float>(cx) + r * g.cos_phi;
      const float v = static_cast<float>(cy) + r * g.sin_phi;
      const bool inside =
          u >= 0.0F && v >= 0.0F && u <= static_cast<float>(width - 1) && v <= static_cast<float>(height - 1);
      if (inside && !seen) {
        g.k_begin = k;
        seen = true;
      }
      if (inside) g.k_end = k + 1;
    }
    slot_[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(rays_.size());
    rays_.push_back(i);
    geometry_.push_back(g);
  }

  // The pixels worth scanning: blocks of a row that can lift a sample of an in-fan ray
  // between r_min and r_max above the threshold. in_fan_prefix[j] counts in-fan rays below j
  // over two turns, so a wrapped ray range is checked in O(1).
  std::vector<int> in_fan_prefix(2 * static_cast<std::size_t>(rays_total_) + 1, 0);
  for (std::size_t j = 0; j < 2 * static_cast<std::size_t>(rays_total_); ++j) {
    in_fan_prefix[j + 1] = in_fan_prefix[j] + (slot_[j % static_cast<std::size_t>(rays_total_)] >= 0 ? 1 : 0);
  }
  const auto any_in_fan = [&](const Reach& reach) {
    if (reach.all_rays || reach.j_hi - reach.j_lo + 1 >= rays_total_) return !rays_.empty();
    const std::int64_t n = rays_total_;
    const std::int64_t lo = ((reach.j_lo % n) + n) % n;
    const std::int64_t hi = lo + (reach.j_hi - reach.j_lo);
    return in_fan_prefix[static_cast<std::size_t>(hi + 1)] - in_fan_prefix[static_cast<std::size_t>(lo)] > 0;
  };
  const float r_in = static_cast<float>(ex.r_min);
  const float r_out = static_cast<float>(ex.r_min + (samples_ - 1));
  for (int v = 0; v < height && samples_ > 0; ++v) {
    const float dy = static_cast<float>(v - cy);
    for (int u0 = 0; u0 < width; u0 += kBlock) {
      const int u1 = std::min(u0 + kBlock, width) - 1;
      const Reach reach =
          reach_of_run(static_cast<float>(u0 - cx), static_cast<float>(u1 - cx), dy, rays_total_);
      if (reach.r_hi < r_in || reach.r_lo > r_out || !any_in_fan(reach)) continue;
      if (!spans_.empty() && spans_.back().row == v && spans_.back().end == u0) {
        spans_.back().end = u1 + 1;
      } else {
        spans_.push_back({v, u0, u1 + 1});
      }
    }
  }
}

Profile Extractor::extract(const FrameView& frame, const FrameInfo& info) const {
  Profile out;
  extract(frame, info, out);
  return out;
}

void Extractor::extract(const FrameView& frame, const FrameInfo& info, Profile& out) const {
  validate(frame);
  if (frame.width != sensor_.camera.width || frame.height != sensor_.camera.height) {
    throw ConfigError("camera", "frame is " + std::to_string(frame.width) + " x " +
                                    std::to_string(frame.height) + " pixels but the sensor's camera is " +
                                    std::to_string(sensor_.camera.width) + " x " +
                                    std::to_string(sensor_.camera.height));
  }
  if (sensor_.camera.bit_depth != 0 && frame.bit_depth != sensor_.camera.bit_depth) {
    throw ConfigError("camera.bit_depth", "frame has " + std::to_string(frame.bit_depth) +
                                              " significant bits but the sensor's camera has " +
                                              std::to_string(sensor_.camera.bit_depth));
  }
  out.frame = info;
  out.rays_total = rays_total_;
  out.rays_in_fan = static_cast<int>(rays_.size());
  out.peaks.clear();
  if (frame.format == PixelFormat::Mono8) {
    extract_typed<std::uint8_t>(frame, out);
  } else {
    extract_typed<std::uint16_t>(frame, out);
  }
  out.rays_with_peak = static_cast<int>(out.peaks.size());
  out.rays_without_peak = out.rays_in_fan - out.rays_with_peak;
  out.saturated = static_cast<int>(
      std::count_if(out.peaks.begin(), out.peaks.end(), [](const Peak& p) { return p.saturated; }));
  out.ambiguous = static_cast<int>(
      std::count_if(out.peaks.begin(), out.peaks.end(), [](const Peak& p) { return p.ambiguous; }));
}

namespace {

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

// One ray's samples, computed on demand into a contiguous range of the scratch buffer.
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
    interior_ = k_begin < k_end && inside(k_begin) && inside(k_end - 1) && px.stride % sizeof(P) == 0;
  }

  int begin() const { return k_begin_; }
  int end() const { return k_end_; }
  bool valid(int k) const { return k >= k_begin_ && k < k_end_; }
  float u(int k) const { return cx_ + (r_min_ + static_cast<float>(k)) * c_; }
  float v(int k) const { return cy_ + (r_min_ + static_cast<float>(k)) * s_; }

  // Makes samples [a, b] (clipped to the ray) available; returns the clipped range.
  void ensure(int a, int b) {
    a = std::max(a, k_begin_);
    b = std::min(b, k_end_ - 1);
    if (a > b) return;
    if (lo_ > hi_ || b < lo_ - 1 || a > hi_ + 1) {  // disjoint: start a new range
      fill(a, b);
      lo_ = a;
      hi_ = b;
      return;
    }
    if (a < lo_) {
      fill(a, lo_ - 1);
      lo_ = a;
    }
    if (b > hi_) {
      fill(hi_ + 1, b);
      hi_ = b;
    }
  }
  float operator[](int k) const { return buf_[k]; }
  int support_max(int k) const { return px_.support_max(u(k), v(k)); }

 private:
  void fill(int a, int b) {
    if (!interior_ || b - a < 16) {  // short stretches (the usual laser line) gain nothing
      for (int k = a; k <= b; ++k) buf_[k] = px_.bilinear(u(k), v(k));
      return;
    }
    // Away from the image's last row and column the four pixels are always there: the
    // positions and weights of a chunk are computed in one vectorisable pass, the pixels
    // read in a second. Same arithmetic as Pixels::bilinear, so the same values.
    constexpr int kChunk = 64;
    const std::ptrdiff_t row = px_.stride / static_cast<std::ptrdiff_t>(sizeof(P));
    const P* base = px_.row(0);
    std::array<std::ptrdiff_t, kChunk> at;  // written before read: no zeroing per call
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
        at[i] = y0 * row + x0;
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
  int lo_ = 0;
  int hi_ = -1;
};

// A run of samples above the threshold, merged across gaps narrower than min_separation.
struct Run {
  int first = 0;
  int last = 0;
  float max = 0;
  int max_first = 0;  // the first plateau of the maximum
  int max_last = 0;
};

// The centre of mass of one run (docs/extraction.md): a window symmetric about the
// current centre, as wide as the farther threshold crossing, with fractional edge
// samples, over intensity minus the mean of the samples just outside it; iterated.
template <typename P>
bool measure(RaySamples<P>& ray, const Run& run, float threshold, const ExtractorOptions& opt, int max_value,
             float r_min, Peak& peak) {
  ray.ensure(run.first - 1, run.last + 1);
  const double t = threshold;
  const double xl = run.first - 1 + (t - ray[run.first - 1]) / (ray[run.first] - ray[run.first - 1]);
  const double xr = run.last + (ray[run.last] - t) / (ray[run.last] - ray[run.last + 1]);
  // Start from the middle of a flat top, or the parabola through the top three samples.
  double p = 0.5 * (run.max_first + run.max_last);
  if (run.max_first == run.max_last) {
    const double y0 = ray[run.max_first - 1];
    const double y1 = ray[run.max_first];
    const double y2 = ray[run.max_first + 1];
    const double curvature = y0 - 2 * y1 + y2;
    if (curvature < 0) p += std::clamp(0.5 * (y0 - y2) / curvature, -0.5, 0.5);
  }
  const double h = std::clamp(std::max(p - xl, xr - p), 1.0, 0.5 * opt.max_width);
  const int nb = opt.background_samples;

  // One step of the fixed point: the centre of mass over [c - h, c + h], with the sums
  // that give Peak::sum and Peak::sigma.
  double s0 = 0;
  double spread = 0;
  double background = 0;
  const auto step = [&](double c, double& next) {
    const double a = c - h;
    const double b = c + h;
    const int ka = static_cast<int>(std::ceil(a - 0.5));
    const int kb = static_cast<int>(std::floor(b + 0.5));
    ray.ensure(ka - nb, kb + nb);
    double left = 0;
    double right = 0;
    int nl = 0;
    int nr = 0;
    for (int j = 1; j <= nb; ++j) {
      if (ray.valid(ka - j)) {
        left += ray[ka - j];
        ++nl;
      }
      if (ray.valid(kb + j)) {
        right += ray[kb + j];
        ++nr;
      }
    }
    if (nl > 0 && nr > 0) {
      background = 0.5 * (left / nl + right / nr);
    } else if (nl + nr > 0) {
      background = (left + right) / (nl + nr);
    } else {
      background = 0;
    }
    double m0 = 0;
    double m1 = 0;
    double m2 = 0;
    for (int k = std::max(ka, ray.begin()); k <= std::min(kb, ray.end() - 1); ++k) {
      // Fraction of the sample's cell [k - 1/2, k + 1/2] inside the window.
      const double w = std::min(b, k + 0.5) - std::max(a, k - 0.5);
      if (w <= 0) continue;
      const double value = w * (ray[k] - background);
      m0 += value;
      m1 += value * k;
      m2 += w * w * (k - c) * (k - c);
    }
    if (!(m0 > 0)) return false;
    next = std::clamp(m1 / m0, xl, xr);
    s0 = m0;
    spread = m2;
    return true;
  };
  // The map contracts linearly near its fixed point, so after two steps Aitken's
  // extrapolation lands on it; further plain steps only where that is not yet within 1e-3 px.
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
      c = std::clamp(c2 + d2 * g / (1 - g), xl, xr);
      break;
    }
    c0 = c1;
    c1 = c2;
    if (!step(c1, c2)) return false;
    c = c2;
  }
  peak.radius = r_min + c;
  peak.intensity = static_cast<float>(run.max - background);
  peak.width = static_cast<float>(2 * h);
  peak.sum = static_cast<float>(s0);
  peak.sigma = static_cast<float>(opt.noise_sigma * std::sqrt(spread) / s0);
  peak.saturated = ray.support_max(run.max_first) >= max_value || ray.support_max(run.max_last) >= max_value;
  return true;
}

// Whether a quarter or more of a sparse grid of the scanned pixels (every 16th row and
// column) is above the threshold: a frame lit far and wide (a lamp, a test pattern), not
// by a line. Every ray is then sampled whole at once; mapping such a frame block by block
// would only run into the budget after most of the work. A wrong guess costs time, never
// a different result.
template <typename P, typename Spans>
bool lit_widely(const Pixels<P>& px, const Spans& spans, P level) {
  std::size_t seen = 0;
  std::size_t bright = 0;
  for (const auto& span : spans) {
    if (span.row % 16 != 0) continue;
    const P* row = px.row(span.row);
    for (int u = (span.begin + 15) / 16 * 16; u < span.end; u += 16) {
      ++seen;
      bright += row[u] > level ? 1 : 0;
    }
  }
  return seen > 0 && 4 * bright >= seen;
}

// What the candidate scan needs of the extractor's fan.
struct FanBins {
  const std::int32_t* slot = nullptr;  // ray index -> position in the fan, or -1
  std::size_t n_fan = 0;
  int rays_total = 0;
  int samples = 0;
  int bin_samples = 1;  // samples per bit of a ray's candidate mask
  float r_min = 0;
};

// Marks, on every in-fan ray a bright run can reach, the radial bins it can reach.
void mark_reach(const Reach& reach, const FanBins& fan, Scratch& tmp) {
  const float k_lo = std::max(reach.r_lo - fan.r_min, 0.0F);
  const float k_hi = reach.r_hi - fan.r_min;
  if (k_hi < 0.0F || k_lo > static_cast<float>(fan.samples - 1)) return;
  const int b0 = static_cast<int>(k_lo) / fan.bin_samples;
  const int b1 = std::min(static_cast<int>(k_hi), fan.samples - 1) / fan.bin_samples;
  const std::uint64_t bits = (b1 == 63 ? ~0ULL : (2ULL << b1) - 1) & ~((1ULL << b0) - 1);
  const auto add = [&](std::size_t s) {
    tmp.bins[s] |= bits;
    tmp.lo[s] = std::min(tmp.lo[s], k_lo);
    tmp.hi[s] = std::max(tmp.hi[s], k_hi);
  };
  if (reach.all_rays || reach.j_hi - reach.j_lo + 1 >= fan.rays_total) {
    for (std::size_t s = 0; s < fan.n_fan; ++s) add(s);
    return;
  }
  const std::int64_t n = fan.rays_total;
  std::int64_t i = ((reach.j_lo % n) + n) % n;
  for (std::int64_t j = reach.j_lo; j <= reach.j_hi; ++j) {
    const std::int32_t s = fan.slot[static_cast<std::size_t>(i)];
    if (s >= 0) add(static_cast<std::size_t>(s));
    if (++i == n) i = 0;
  }
}

// A frame bright nearly everywhere is cheaper to sample densely than to map block by block.
void mark_every_ray_whole(const FanBins& fan, Scratch& tmp) {
  std::fill_n(tmp.bins.begin(), fan.n_fan, ~0ULL);
  std::fill_n(tmp.lo.begin(), fan.n_fan, 0.0F);
  std::fill_n(tmp.hi.begin(), fan.n_fan, static_cast<float>(fan.samples));
}

// 1. Candidate scan: the bright blocks of the annulus tell each ray which of its 64 radial
//    bins can hold a sample above the threshold; the others are known dark without being read.
template <typename P, typename Spans>
void scan_candidates(const Pixels<P>& px, const Spans& spans, P level, float cx, float cy, const FanBins& fan,
                     Scratch& tmp) {
  if (lit_widely(px, spans, level)) {
    mark_every_ray_whole(fan, tmp);
    return;
  }
  const std::size_t block_budget = 16 * fan.n_fan + 1024;
  std::size_t bright_blocks = 0;
  for (const auto& span : spans) {
    const P* row = px.row(span.row);
    const float dy = static_cast<float>(span.row) - cy;
    for (int u0 = span.begin; u0 < span.end; u0 += kBlock) {
      const int u1 = std::min(u0 + kBlock, span.end);
      if (u1 - u0 == kBlock && u0 + kDarkBlock <= span.end && block_max<P, kDarkBlock>(row + u0) <= level) {
        u0 += kDarkBlock - kBlock;  // a whole dark stretch at once
        continue;
      }
      if ((u1 - u0 == kBlock ? block_max<P, kBlock>(row + u0) : range_max(row + u0, row + u1)) <= level)
        continue;
      int first = u0;
      while (row[first] <= level) ++first;
      int last = u1 - 1;
      while (row[last] <= level) --last;
      mark_reach(
          reach_of_run(static_cast<float>(first) - cx, static_cast<float>(last) - cx, dy, fan.rays_total),
          fan, tmp);
      if (++bright_blocks > block_budget) break;
    }
    if (bright_blocks > block_budget) {
      mark_every_ray_whole(fan, tmp);
      return;
    }
  }
}

// The complete runs of one ray as they close, and the one the selection rule keeps.
struct RunChoice {
  int k_begin = 0;  // a run touching either end of the ray is cut off: its centre cannot be measured
  int k_end = 0;
  PeakSelection selection = PeakSelection::Strongest;
  Run best;
  int peaks = 0;
  bool have_best = false;

  void close(const Run& run) {
    if (run.first <= k_begin || run.last >= k_end - 1) return;
    ++peaks;
    const bool take = !have_best || (selection == PeakSelection::Strongest && run.max > best.max) ||
                      selection == PeakSelection::Farthest;
    if (take) {
      best = run;
      have_best = true;
    }
  }
};

// 2. One ray: samples its candidate bins `bins` (trimmed to [lo, hi]), finds the runs above
//    the threshold and returns which one the selection keeps.
template <typename P>
RunChoice choose_run(RaySamples<P>& ray, std::uint64_t bins, float lo, float hi, int bin, float threshold,
                     const ExtractorOptions& options, RunChoice choice) {
  Run current;
  bool open = false;
  int gap = 0;
  int next = choice.k_begin;  // first sample not yet classified
  while (bins != 0) {
    // One group of consecutive candidate bins; everything between groups is dark.
    const int b0 = std::countr_zero(bins);
    const int b1 = b0 + std::countr_one(bins >> b0);  // one past the group
    bins = b1 >= 64 ? 0 : bins & (~0ULL << b1);
    // The outermost groups are trimmed to the nearest and farthest marked sample.
    const int ka = std::max({b0 * bin, choice.k_begin, static_cast<int>(std::ceil(lo))});
    const int kb = std::min({b1 * bin, choice.k_end, static_cast<int>(std::floor(hi)) + 1}) - 1;
    if (ka > kb) continue;
    if (ka > next && open) {
      gap += ka - next;
      if (gap >= options.min_separation) {
        choice.close(current);
        open = false;
        gap = 0;
      }
    }
    ray.ensure(ka, kb);
    for (int k = ka; k <= kb; ++k) {
      const float value = ray[k];
      if (value > threshold) {
        if (!open) {
          current = Run{k, k, value, k, k};
          open = true;
        } else {
          current.last = k;
          if (value > current.max) {
            current.max = value;
            current.max_first = current.max_last = k;
          } else if (value == current.max && current.max_last == k - 1 && gap == 0) {
            current.max_last = k;
          }
        }
        gap = 0;
      } else if (open && ++gap >= options.min_separation) {
        choice.close(current);
        open = false;
        gap = 0;
      }
    }
    next = kb + 1;
  }
  if (open) choice.close(current);
  return choice;
}

// Sizes the scratch for `n_fan` rays of `samples` samples and clears the candidate bins.
void reset_candidates(Scratch& tmp, std::size_t n_fan, int samples) {
  if (tmp.bins.size() < n_fan) {
    tmp.bins.resize(n_fan);
    tmp.lo.resize(n_fan);
    tmp.hi.resize(n_fan);
  }
  if (tmp.samples.size() < static_cast<std::size_t>(samples))
    tmp.samples.resize(static_cast<std::size_t>(samples));
  std::fill_n(tmp.bins.begin(), n_fan, 0);
  std::fill_n(tmp.lo.begin(), n_fan, static_cast<float>(samples));
  std::fill_n(tmp.hi.begin(), n_fan, -1.0F);
}

}  // namespace

template <typename P>
void Extractor::extract_typed(const FrameView& frame, Profile& out) const {
  const std::size_t n_fan = rays_.size();
  if (n_fan == 0 || samples_ == 0) return;
  Scratch& tmp = scratch();
  reset_candidates(tmp, n_fan, samples_);

  const Pixels<P> px{frame.data, frame.stride, frame.width, frame.height};
  const float threshold = static_cast<float>(sensor_.extraction.threshold);
  const int max_value = frame.max_value();
  if (threshold >= static_cast<float>(max_value)) return;  // nothing can rise above it
  const P level = static_cast<P>(std::floor(threshold));   // pixel > threshold <=> pixel > level
  const float cx = static_cast<float>(sensor_.center.x());
  const float cy = static_cast<float>(sensor_.center.y());
  const float r_min = static_cast<float>(sensor_.extraction.r_min);
  const FanBins fan{slot_.data(), n_fan, rays_total_, samples_, bin_samples_, r_min};
  scan_candidates(px, spans_, level, cx, cy, fan, tmp);

  // 2. Per ray: sample the candidate bins, find the runs above the threshold, select
  //    one and measure its centre of mass.
  for (std::size_t s = 0; s < n_fan; ++s) {
    if (tmp.bins[s] == 0) continue;
    const RayGeometry& g = geometry_[s];
    RaySamples<P> ray(px, tmp.samples.data(), cx, cy, r_min, g.cos_phi, g.sin_phi, g.k_begin, g.k_end);
    const RunChoice choice = choose_run(ray, tmp.bins[s], tmp.lo[s], tmp.hi[s], bin_samples_, threshold,
                                        options_, RunChoice{g.k_begin, g.k_end, options_.selection});
    if (!choice.have_best) continue;

    Peak peak;
    peak.ray = rays_[s];
    peak.ambiguous = choice.peaks > 1;
    if (measure(ray, choice.best, threshold, options_, max_value, r_min, peak)) out.peaks.push_back(peak);
  }
}

template void Extractor::extract_typed<std::uint8_t>(const FrameView&, Profile&) const;
template void Extractor::extract_typed<std::uint16_t>(const FrameView&, Profile&) const;

}  // namespace omniprof
