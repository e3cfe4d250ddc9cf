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
#include "peak_centre.hpp"
#include "peak_continuity.hpp"
#include "ray_samples.hpp"

namespace omniprof {
namespace {

// A bilinear sample at distance < sqrt(2) from a pixel is the only kind that pixel can
// lift above the threshold; 1.5 leaves room for float rounding.
constexpr float kReach = 1.5F;
// Pixels this close to the centre may touch any ray.
constexpr float kNearCentre = 3.0F;
// Columns per block of the candidate scan.
constexpr int kBlock = 32;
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

// Smallest of N pixels; a fixed trip count the compiler turns into packed min instructions.
template <typename P, int N>
P block_min(const P* p) {
  P m = std::numeric_limits<P>::max();
  for (int k = 0; k < N; ++k) m = std::min(m, p[k]);
  return m;
}

template <typename P>
void range_min_max(const P* begin, const P* end, P& lo, P& hi) {
  lo = *begin;
  hi = *begin;
  for (const P* p = begin; p < end; ++p) {
    lo = std::min(lo, *p);
    hi = std::max(hi, *p);
  }
}

// Columns the scan clears with one vectorised max when they are dark, as most are.
constexpr int kDarkBlock = 8 * kBlock;

// Largest of N pixels; a fixed trip count the compiler turns into packed max instructions.
template <typename P, int N>
P block_max(const P* p) {
  P m = 0;
  for (int k = 0; k < N; ++k) m = std::max(m, p[k]);
  return m;
}

// Columns and rows of a background tile of the candidate scan.
constexpr int kTile = 32;
// A block is then one row of one tile.
static_assert(kTile == kBlock);
// Candidates kept per ray (the highest).
constexpr int kCandidates = 4;
// Peaks narrower than this (second moment, samples^2) are single pixels: hot pixels, not light.
constexpr double kSpikeMoment = 0.45;
// Continuity: the most a line's radius moves from one ray to the next, pixels.
constexpr float kContinuityStep = 3.0F;

// Pixels from the brightest pixel of a candidate block to the ones it must outshine: beyond
// a line's half width (3 sigma of the widest defocus the field preset renders).
constexpr int kBumpReach = 8;
// A line's pixels next to its crest keep 60 % of its height (1-sigma >= 1 px); a hot pixel's
// fall to the background.
constexpr float kNeighbourShare = 0.3F;

// Per-thread scratch: grows to the largest configuration seen, then never allocates.
struct Scratch {
  std::vector<std::uint64_t> bins;  // per in-fan ray: radial bins that may hold a peak sample
  std::vector<float> lo;            // per in-fan ray: the nearest and farthest such sample
  std::vector<float> hi;
  std::vector<float> samples;
  std::vector<float> background;  // per sample of the current ray
  std::vector<float> prefix;      // sliding-minimum work space
  std::vector<float> suffix;
  std::vector<std::uint16_t> block_max;    // per scan block
  std::vector<std::uint16_t> block_min;    // per scan block
  std::vector<std::uint16_t> tile_minima;  // kTile per tile of a row of tiles: its rows' minima
  std::vector<int> tile_count;             // per tile of a row of tiles
  std::vector<std::uint16_t> tile_level;   // per tile of a row of tiles: the median, once needed
  std::vector<std::uint8_t> tile_median;   // per tile of a row of tiles: tile_level holds it
  std::vector<std::uint16_t> tile_low;     // per tile of a row of tiles: the least of its rows' minima
  std::vector<std::uint8_t> tile_bright;   // per tile of a row of tiles: a block above the threshold
  std::vector<extraction::Run> runs;       // kCandidates per in-fan ray
  extraction::CandidateTable table;
  std::vector<std::int32_t> choice;
  std::vector<std::int32_t> credible;  // per in-fan ray, under continuity

  void reserve(std::size_t rays, std::size_t samples_per_ray, std::size_t blocks, std::size_t tiles_x) {
    const auto grow = [](auto& v, std::size_t n) {
      if (v.size() < n) v.resize(n);
    };
    grow(bins, rays);
    grow(lo, rays);
    grow(hi, rays);
    grow(choice, rays);
    grow(credible, rays);
    grow(runs, rays * kCandidates);
    table.per_ray = kCandidates;
    table.reserve(rays);
    for (auto* v : {&samples, &background, &prefix, &suffix}) grow(*v, samples_per_ray);
    grow(block_max, blocks);
    grow(block_min, blocks);
    grow(tile_minima, tiles_x * kTile);
    grow(tile_count, tiles_x);
    grow(tile_level, tiles_x);
    grow(tile_low, tiles_x);
    grow(tile_median, tiles_x);
    grow(tile_bright, tiles_x);
  }
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// bg[i] = max(min x[i - w .. i], min x[i .. i + w]) for i in [0, n), windows clipped to
// [0, n) (van Herk / Gil-Werman: three passes whatever w).
void sliding_background(const float* x, int n, int w, float* pre, float* suf, float* bg) {
  const int span = w + 1;
  for (int b = 0; b < n; b += span) {  // blocks of w + 1: running minima from either end
    const int e = std::min(b + span, n) - 1;
    pre[b] = x[b];
    for (int i = b + 1; i <= e; ++i) pre[i] = std::min(pre[i - 1], x[i]);
    suf[e] = x[e];
    for (int i = e - 1; i >= b; --i) suf[i] = std::min(suf[i + 1], x[i]);
  }
  const int lo = std::min(w, n);
  const int hi = std::max(n - w, lo);
  for (int i = 0; i < lo; ++i)
    bg[i] = std::max(pre[i], i + w <= n - 1 ? std::min(suf[i], pre[i + w]) : std::min(suf[i], pre[n - 1]));
  for (int i = lo; i < hi; ++i) bg[i] = std::max(std::min(suf[i - w], pre[i]), std::min(suf[i], pre[i + w]));
  for (int i = hi; i < n; ++i) {
    const float left = i - w >= 0 ? std::min(suf[i - w], pre[i]) : pre[i];
    bg[i] = std::max(left, std::min(suf[i], pre[n - 1]));
  }
}

}  // namespace

PeakSelection parse_peak_selection(const std::string& name) {
  if (name == "strongest") return PeakSelection::Strongest;
  if (name == "nearest") return PeakSelection::Nearest;
  if (name == "farthest") return PeakSelection::Farthest;
  if (name == "continuity") return PeakSelection::Continuity;
  throw ConfigError("selection", "'" + name + "' is not one of strongest, nearest, farthest, continuity");
}

std::string peak_selection_name(PeakSelection selection) {
  switch (selection) {
    case PeakSelection::Nearest:
      return "nearest";
    case PeakSelection::Farthest:
      return "farthest";
    case PeakSelection::Continuity:
      return "continuity";
    case PeakSelection::Strongest:
      break;
  }
  return "strongest";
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
  for (const Span& span : spans_)
    blocks_ += static_cast<std::size_t>((span.end - span.begin + kBlock - 1) / kBlock);
  tiles_x_ = (width + kTile - 1) / kTile;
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
  out.rejected.clear();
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

using extraction::Pixels;
using extraction::RaySamples;
using extraction::Run;

// Which samples of one ray were marked by the scan, and the ray's own settings.
struct RayScan {
  std::uint64_t bins = 0;
  float lo = 0;
  float hi = 0;
  int bin = 1;
  int k_begin = 0;
  int k_end = 0;
};

// The credible peaks of one ray (at most kCandidates, the highest kept) and how many there were.
struct RayPeaks {
  Run* runs = nullptr;
  int kept = 0;
  int credible = 0;
};

// A single hot pixel lifts at most two samples of a ray, a line at least three: its second
// moment about the top tells them apart.
template <typename P>
bool is_spike(const RaySamples<P>& ray, const Run& run, float base) {
  if (run.last - run.first > 2) return false;
  double m0 = 0;
  double m2 = 0;
  for (int d = -2; d <= 2; ++d) {
    const int k = run.max_first + d;
    if (!ray.valid(k)) continue;
    const double v = std::max(0.0F, ray[k] - base);
    m0 += v;
    m2 += v * d * d;
  }
  return m0 > 0 && m2 / m0 < kSpikeMoment;
}

void keep_highest(RayPeaks& peaks, const Run& run) {
  ++peaks.credible;
  if (peaks.kept < kCandidates) {
    peaks.runs[peaks.kept++] = run;
    return;
  }
  Run* low = std::min_element(peaks.runs, peaks.runs + kCandidates,
                              [](const Run& a, const Run& b) { return a.height < b.height; });
  if (run.height > low->height) *low = run;
}

// Samples the marked bins of a ray and collects its peaks: runs of samples more than
// `threshold` above their local background (sliding_background over +-w samples),
// merged across gaps narrower than min_separation.
template <typename P>
void find_peaks(RaySamples<P>& ray, const RayScan& scan, float threshold, int w, int min_separation,
                Scratch& tmp, RayPeaks& peaks) {
  Run current;
  bool open = false;
  int gap = 0;
  const float* bg = tmp.background.data();
  // A run touching the end of the ray is cut off: its centre cannot be measured.
  const auto close = [&](Run run) {
    if (run.first <= scan.k_begin || run.last >= scan.k_end - 1) return;
    if (is_spike(ray, run, bg[run.max_first])) return;
    run.position = 0.5F * static_cast<float>(run.max_first + run.max_last);
    keep_highest(peaks, run);
  };
  std::uint64_t bins = scan.bins;
  int next = scan.k_begin;  // first sample not yet classified
  while (bins != 0) {
    // One group of consecutive candidate bins; everything between groups is background.
    const int b0 = std::countr_zero(bins);
    const int b1 = b0 + std::countr_one(bins >> b0);  // one past the group
    bins = b1 >= 64 ? 0 : bins & (~0ULL << b1);
    const int ka = std::max({b0 * scan.bin, scan.k_begin, static_cast<int>(std::ceil(scan.lo))});
    const int kb = std::min({b1 * scan.bin, scan.k_end, static_cast<int>(std::floor(scan.hi)) + 1}) - 1;
    if (ka > kb) continue;
    if (ka > next && open) {
      gap += ka - next;
      if (gap >= min_separation) {
        close(current);
        open = false;
        gap = 0;
      }
    }
    // The background of every sample of the group sees its whole +-w neighbourhood.
    const int ea = std::max(ka - w, scan.k_begin);
    const int eb = std::min(kb + w, scan.k_end - 1);
    ray.ensure(ea, eb);
    sliding_background(&tmp.samples[static_cast<std::size_t>(ea)], eb - ea + 1, w, tmp.prefix.data(),
                       tmp.suffix.data(), &tmp.background[static_cast<std::size_t>(ea)]);
    for (int k = ka; k <= kb; ++k) {
      const float value = ray[k];
      const float above = value - bg[k];
      if (above > threshold) {
        if (!open) {
          current = Run{k, k, value, above, k, k, 0};
          open = true;
        } else {
          current.last = k;
          current.height = std::max(current.height, above);
          if (value > current.max) {
            current.max = value;
            current.max_first = current.max_last = k;
          } else if (value == current.max && current.max_last == k - 1 && gap == 0) {
            current.max_last = k;
          }
        }
        gap = 0;
      } else if (open && ++gap >= min_separation) {
        close(current);
        open = false;
        gap = 0;
      }
    }
    next = kb + 1;
  }
  if (open) close(current);
}

// The run a ray reports under strongest, nearest or farthest (runs are in radial order).
const Run* select_run(const RayPeaks& peaks, PeakSelection selection) {
  if (peaks.kept == 0) return nullptr;
  const Run* best = &peaks.runs[0];
  for (int i = 1; i < peaks.kept; ++i) {
    const Run& r = peaks.runs[i];
    const bool farther = r.first > best->first;
    if ((selection == PeakSelection::Farthest && farther) ||
        (selection == PeakSelection::Nearest && !farther) ||
        (selection != PeakSelection::Farthest && selection != PeakSelection::Nearest &&
         (r.height > best->height || (r.height == best->height && !farther)))) {
      best = &r;
    }
  }
  return best;
}

void add_rejected(Profile& out, std::int32_t ray, const RayPeaks& peaks, const Run* chosen, float r_min) {
  for (int i = 0; i < peaks.kept; ++i) {
    if (&peaks.runs[i] == chosen) continue;
    out.rejected.push_back({ray, r_min + peaks.runs[i].position, peaks.runs[i].height});
  }
}

// What marking needs of the extractor's geometry.
struct BinMap {
  const std::vector<std::int32_t>& slot;  // ray index -> in-fan slot, or -1
  std::size_t n_fan;
  int rays_total;
  int samples;
  int bin;
  float r_min;
};

// Marks the radial bins a candidate block can reach on every in-fan ray passing near it.
void mark_rays(const Reach& reach, const BinMap& map, Scratch& tmp) {
  const float k_lo = std::max(reach.r_lo - map.r_min, 0.0F);
  const float k_hi = reach.r_hi - map.r_min;
  if (k_hi < 0.0F || k_lo > static_cast<float>(map.samples - 1)) return;
  const int b0 = static_cast<int>(k_lo) / map.bin;
  const int b1 = std::min(static_cast<int>(k_hi), map.samples - 1) / map.bin;
  const std::uint64_t bits = (b1 == 63 ? ~0ULL : (2ULL << b1) - 1) & ~((1ULL << b0) - 1);
  const auto add = [&](std::size_t s) {
    tmp.bins[s] |= bits;
    tmp.lo[s] = std::min(tmp.lo[s], k_lo);
    tmp.hi[s] = std::max(tmp.hi[s], k_hi);
  };
  if (reach.all_rays || reach.j_hi - reach.j_lo + 1 >= map.rays_total) {
    for (std::size_t s = 0; s < map.n_fan; ++s) add(s);
    return;
  }
  const std::int64_t n = map.rays_total;
  std::int64_t i = ((reach.j_lo % n) + n) % n;
  for (std::int64_t j = reach.j_lo; j <= reach.j_hi; ++j) {
    const std::int32_t s = map.slot[static_cast<std::size_t>(i)];
    if (s >= 0) add(static_cast<std::size_t>(s));
    if (++i == n) i = 0;
  }
}

// Whether the middle u of a candidate block's brightest pixels on row v can be a line's:
// it stands out of the pixels kBumpReach away on both sides along its row or its column
// (a lamp's soft edge or a gradient rises on one side only, a line falls on both), and its
// four neighbours are not all near the background (a hot pixel). Half the threshold
// leaves room for the noise of single pixels.
template <typename P>
bool could_be_line(const Pixels<P>& px, int u, int v, float base, float threshold) {
  const auto at = [&](int x, int y) {
    return static_cast<float>(px.row(std::clamp(y, 0, px.height - 1))[std::clamp(x, 0, px.width - 1)]);
  };
  const float peak = at(u, v);
  const float near = base + kNeighbourShare * (peak - base);
  if (at(u - 1, v) < near && at(u + 1, v) < near && at(u, v - 1) < near && at(u, v + 1) < near) return false;
  const float margin = 0.5F * threshold;
  return peak - std::max(at(u - kBumpReach, v), at(u + kBumpReach, v)) > margin ||
         peak - std::max(at(u, v - kBumpReach), at(u, v + kBumpReach)) > margin;
}

// The middle of the brightest pixels of row[u0, u1).
template <typename P>
int brightest(const P* row, int u0, int u1, P max) {
  int first = u0;
  while (row[first] != max) ++first;
  int last = u1 - 1;
  while (row[last] != max) --last;
  return (first + last) / 2;
}

}  // namespace

// The candidate scan (docs/extraction.md, "Finding the peak"), one row of tiles at a time
// so that its pixels are still in cache when read again: a block of a row is a candidate
// when a pixel exceeds its level by the threshold; the rays passing near it get its radial
// bins marked. Returns false when so many blocks are candidates that every ray is better
// sampled whole.
template <typename P>
bool Extractor::scan(const FrameView& frame) const {
  Scratch& tmp = scratch();
  const Pixels<P> px{frame.data, frame.stride, frame.width, frame.height};
  const float threshold = static_cast<float>(sensor_.extraction.threshold);
  // A stretch of kDarkBlock columns at or below the threshold (most of a frame) holds no
  // candidate whatever its level, and its blocks' minima count as 0: lower, hence safe.
  const P dark = static_cast<P>(std::floor(threshold));
  const std::size_t budget = 16 * rays_.size() + 1024;
  std::size_t candidates = 0;
  const float cx = static_cast<float>(sensor_.center.x());
  const float cy = static_cast<float>(sensor_.center.y());
  const BinMap bins{slot_,    rays_.size(), rays_total_,
                    samples_, bin_samples_, static_cast<float>(sensor_.extraction.r_min)};
  const auto tiles_x = static_cast<std::size_t>(tiles_x_);
  std::size_t b = 0;   // first block of the current row of tiles
  std::size_t s0 = 0;  // its first span
  while (s0 < spans_.size()) {
    const int tile_row = spans_[s0].row / kTile;
    std::size_t s1 = s0;
    while (s1 < spans_.size() && spans_[s1].row / kTile == tile_row) ++s1;
    // 1. Every block's maximum and minimum; each tile collects its rows' minima (a block
    //    is one row of one tile).
    std::fill_n(tmp.tile_count.begin(), tiles_x, 0);
    std::fill_n(tmp.tile_bright.begin(), tiles_x, 0);
    std::size_t e = b;
    for (std::size_t s = s0; s < s1; ++s) {
      const Span& span = spans_[s];
      const P* row = px.row(span.row);
      int dark_from = span.begin;  // where a dark stretch may begin: not inside one just found lit
      for (int u0 = span.begin; u0 < span.end; u0 += kBlock, ++e) {
        const auto tile = static_cast<std::size_t>(u0 / kTile);
        const bool stretch = u0 >= dark_from && u0 + kDarkBlock <= span.end;
        if (stretch) dark_from = u0 + kDarkBlock;
        if (stretch && block_max<P, kDarkBlock>(row + u0) <= dark) {
          for (int j = 0; j < kDarkBlock / kBlock; ++j) {
            tmp.block_max[e + static_cast<std::size_t>(j)] = 0;
            tmp.block_min[e + static_cast<std::size_t>(j)] = 0;
            tmp.tile_minima[(tile + static_cast<std::size_t>(j)) * kTile +
                            tmp.tile_count[tile + static_cast<std::size_t>(j)]++] = 0;
          }
          e += kDarkBlock / kBlock - 1;
          u0 += kDarkBlock - kBlock;
          continue;
        }
        // A block at or below the threshold is no candidate either, and its minimum counts as 0.
        const bool whole = u0 + kBlock <= span.end;
        P lo = 0;
        P hi = 0;
        if (!whole) {
          range_min_max(row + u0, row + span.end, lo, hi);
        } else if ((hi = block_max<P, kBlock>(row + u0)) > dark) {
          lo = block_min<P, kBlock>(row + u0);
        }
        if (hi <= dark) lo = 0;
        tmp.block_max[e] = hi;
        tmp.block_min[e] = lo;
        tmp.tile_bright[tile] |= hi > dark ? 1 : 0;
        tmp.tile_minima[tile * kTile + tmp.tile_count[tile]++] = lo;
      }
    }
    // 2. A tile's level is the median of its rows' minima: about 2 noise sigmas below the
    //    background, where the minimum of all its pixels lies more than 3 below, and
    //    untouched by a line filling a few rows. A block takes its own minimum when lower
    //    (the dark side of a lamp's edge or of a gradient). The median is taken only for a
    //    block that exceeds the least of the minima by the threshold (few do).
    for (std::size_t t = 0; t < tiles_x; ++t) {
      const int n = tmp.tile_count[t];
      if (n == 0 || !tmp.tile_bright[t]) continue;  // no block there can be a candidate
      const std::uint16_t* m = &tmp.tile_minima[t * kTile];
      tmp.tile_low[t] = *std::min_element(m, m + n);
      tmp.tile_median[t] = 0;
    }
    const auto tile_level = [&](std::size_t t) {
      if (!tmp.tile_median[t]) {
        std::uint16_t* m = &tmp.tile_minima[t * kTile];
        const int n = tmp.tile_count[t];
        std::nth_element(m, m + n / 2, m + n);
        tmp.tile_level[t] = m[n / 2];
        tmp.tile_median[t] = 1;
      }
      return tmp.tile_level[t];
    };
    // 3. The candidate blocks tell the rays passing near them which radial bins to sample.
    e = b;
    for (std::size_t s = s0; s < s1; ++s) {
      const Span& span = spans_[s];
      const P* row = px.row(span.row);
      for (int u0 = span.begin; u0 < span.end; u0 += kBlock, ++e) {
        if (tmp.block_max[e] <= dark) continue;
        const auto tile = static_cast<std::size_t>(u0 / kTile);
        const auto hi = static_cast<float>(tmp.block_max[e]);
        const auto low = static_cast<float>(tmp.tile_low[tile]);
        if (hi <= std::floor(low + threshold)) continue;  // no level of this tile makes it a candidate
        const int u1 = std::min(u0 + kBlock, span.end);
        const int top = brightest(row, u0, u1, static_cast<P>(tmp.block_max[e]));
        if (!could_be_line(px, top, span.row, low, threshold)) continue;
        const std::uint16_t base = std::min(tmp.block_min[e], tile_level(tile));
        const float level =
            std::floor(static_cast<float>(base) + threshold);  // pixel > level <=> pixel > base + threshold
        if (hi <= level) continue;
        if (++candidates > budget) return false;
        int first = u0;
        while (static_cast<float>(row[first]) <= level) ++first;
        int last = u1 - 1;
        while (static_cast<float>(row[last]) <= level) --last;
        mark_rays(reach_of_run(static_cast<float>(first) - cx, static_cast<float>(last) - cx,
                               static_cast<float>(span.row) - cy, rays_total_),
                  bins, tmp);
      }
    }
    b = e;
    s0 = s1;
  }
  return true;
}

template <typename P>
void Extractor::extract_typed(const FrameView& frame, Profile& out) const {
  const std::size_t n_fan = rays_.size();
  if (n_fan == 0 || samples_ == 0) return;
  const int max_value = frame.max_value();
  const float threshold = static_cast<float>(sensor_.extraction.threshold);
  if (threshold >= static_cast<float>(max_value)) return;  // nothing can rise above it
  Scratch& tmp = scratch();
  tmp.reserve(n_fan, static_cast<std::size_t>(samples_), blocks_, static_cast<std::size_t>(tiles_x_));
  std::fill_n(tmp.bins.begin(), n_fan, 0);
  std::fill_n(tmp.lo.begin(), n_fan, static_cast<float>(samples_));
  std::fill_n(tmp.hi.begin(), n_fan, -1.0F);
  if (!scan<P>(frame)) {
    std::fill_n(tmp.bins.begin(), n_fan, ~0ULL);
    std::fill_n(tmp.lo.begin(), n_fan, 0.0F);
    std::fill_n(tmp.hi.begin(), n_fan, static_cast<float>(samples_));
  }

  const Pixels<P> px{frame.data, frame.stride, frame.width, frame.height};
  const float cx = static_cast<float>(sensor_.center.x());
  const float cy = static_cast<float>(sensor_.center.y());
  const float r_min = static_cast<float>(sensor_.extraction.r_min);
  const int w = std::max(options_.max_width / 2, 2);
  const extraction::MeasureParams mp{
      options_.max_width, options_.noise_sigma, options_.background_samples, w, max_value, r_min};
  const bool continuity = options_.selection == PeakSelection::Continuity;
  const auto ray_at = [&](std::size_t s) {
    const RayGeometry& g = geometry_[s];
    return RaySamples<P>(px, tmp.samples.data(), cx, cy, r_min, g.cos_phi, g.sin_phi, g.k_begin, g.k_end);
  };
  const auto report = [&](std::size_t s, RaySamples<P>& ray, const RayPeaks& peaks, const Run* run) {
    if (options_.keep_rejected) add_rejected(out, rays_[s], peaks, run, r_min);
    if (run == nullptr) return;
    Peak peak;
    peak.ray = rays_[s];
    peak.ambiguous = peaks.credible > 1;
    if (extraction::measure(ray, *run, mp, peak)) out.peaks.push_back(peak);
  };

  // Per ray: the candidate bins sampled, the peaks found; one selected and measured now,
  // or, under continuity, once every ray's candidates are known.
  for (std::size_t s = 0; s < n_fan; ++s) {
    RayPeaks peaks{&tmp.runs[s * kCandidates], 0, 0};
    tmp.table.count[s] = 0;
    if (tmp.bins[s] == 0) continue;
    const RayGeometry& g = geometry_[s];
    RaySamples<P> ray = ray_at(s);
    find_peaks(ray, RayScan{tmp.bins[s], tmp.lo[s], tmp.hi[s], bin_samples_, g.k_begin, g.k_end}, threshold,
               w, options_.min_separation, tmp, peaks);
    if (!continuity) {
      if (peaks.credible > 0) report(s, ray, peaks, select_run(peaks, options_.selection));
      continue;
    }
    tmp.table.count[s] = peaks.kept;
    tmp.credible[s] = peaks.credible;
    for (int i = 0; i < peaks.kept; ++i) {
      tmp.table.position[s * kCandidates + static_cast<std::size_t>(i)] = peaks.runs[i].position;
      tmp.table.height[s * kCandidates + static_cast<std::size_t>(i)] = peaks.runs[i].height;
    }
  }
  if (!continuity) return;
  std::copy(rays_.begin(), rays_.end(), tmp.table.ray.begin());
  extraction::choose_by_continuity(tmp.table, n_fan, kContinuityStep, tmp.choice);
  for (std::size_t s = 0; s < n_fan; ++s) {
    if (tmp.table.count[s] == 0) continue;
    RayPeaks peaks{&tmp.runs[s * kCandidates], tmp.table.count[s], tmp.credible[s]};
    RaySamples<P> ray = ray_at(s);
    report(s, ray, peaks, tmp.choice[s] < 0 ? nullptr : &peaks.runs[tmp.choice[s]]);
  }
}

template void Extractor::extract_typed<std::uint8_t>(const FrameView&, Profile&) const;
template void Extractor::extract_typed<std::uint16_t>(const FrameView&, Profile&) const;

}  // namespace omniprof
