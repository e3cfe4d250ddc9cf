// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/extractor.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// The rays and radii the pixels of a rectangle [dx0, dx1] x [dy0, dy1] (relative to the
// mirror centre) can influence.
struct Reach {
  float r_lo = 0;
  float r_hi = 0;
  std::int64_t j_lo = 0;  // ray indices, unwrapped (may be < 0 or >= N)
  std::int64_t j_hi = 0;
  bool all_rays = false;
};

Reach reach_of_rect(float dx0, float dx1, float dy0, float dy1, int rays) {
  Reach out;
  const auto nearest = [](float a, float b) {
    return a <= 0.0F && b >= 0.0F ? 0.0F : std::min(a * a, b * b);
  };
  const float r_near = std::sqrt(nearest(dx0, dx1) + nearest(dy0, dy1));
  out.r_lo = r_near - kReach;
  out.r_hi = std::sqrt(std::max(dx0 * dx0, dx1 * dx1) + std::max(dy0 * dy0, dy1 * dy1)) + kReach;
  if (r_near < kNearCentre) {
    out.all_rays = true;
    return out;
  }
  // A rectangle that misses the centre spans less than pi; left of the centre across the
  // negative x axis atan2 jumps from pi to -pi, so there angles are taken in (0, 2 pi).
  const bool across_cut = dx1 < 0.0F && dy0 < 0.0F && dy1 >= 0.0F;
  float lo = std::numeric_limits<float>::max();
  float hi = std::numeric_limits<float>::lowest();
  for (const float dy : {dy0, dy1}) {
    for (const float dx : {dx0, dx1}) {
      float a = fast_atan2(dy, dx);
      if (across_cut && a < 0.0F) a += 2.0F * std::numbers::pi_v<float>;
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
  }
  // asin(x) <= x (1 + x^2 / 5) for x <= 1/2, which r_near >= 3 guarantees.
  const float x = kReach / r_near;
  const float delta = x * (1.0F + 0.2F * x * x) + kAtanSlack;
  const float scale = static_cast<float>(rays) / (2.0F * std::numbers::pi_v<float>);
  out.j_lo = static_cast<std::int64_t>(std::floor((lo - delta) * scale));
  out.j_hi = static_cast<std::int64_t>(std::ceil((hi + delta) * scale));
  return out;
}

// The candidate scan's cells: kCellRows rows by kCellCols columns, one vector of 8-bit
// pixels wide, so a cell's maximum and minimum take one packed max and min a row.
constexpr int kCellRows = 8;
constexpr int kCellCols = 16;
// Pixels from a candidate's crest to the ones it must outshine: beyond a line's half width
// (3 sigma of the widest defocus the field preset renders).
constexpr int kBumpReach = 8;

// Candidates kept per ray (the highest).
constexpr int kCandidates = 4;
// Peaks narrower than this (second moment, samples^2) are single pixels: hot pixels, not light.
constexpr double kSpikeMoment = 0.45;
// Continuity: the most a line's radius moves from one ray to the next, pixels.
constexpr float kContinuityStep = 3.0F;

// Per-thread scratch: grows to the largest configuration seen, then never allocates.
struct Scratch {
  std::vector<std::uint64_t> bins;  // per in-fan ray: radial bins that may hold a peak sample
  std::vector<float> lo;            // per in-fan ray: the nearest and farthest such sample
  std::vector<float> hi;
  std::vector<float> samples;
  std::vector<float> background;  // per sample of the current ray
  std::vector<float> prefix;      // sliding-minimum work space
  std::vector<float> suffix;
  std::vector<std::uint16_t> cell_max;    // per cell of the scan grid (0 where not scanned)
  std::vector<std::uint16_t> cell_floor;  // per cell (the largest value where not scanned)
  std::vector<std::uint16_t> row_floor;   // per cell: the least floor of it and its left and right
  std::vector<std::uint8_t> bright;       // per cell of the run at hand: its maximum clears its level
  std::vector<extraction::Run> runs;      // kCandidates per in-fan ray
  extraction::CandidateTable table;
  std::vector<std::int32_t> choice;
  // Under continuity, per in-fan ray: how many credible peaks; the one candidate measured
  // (measure() succeeded) or the row of `kept` holding the samples of a ray with several,
  // and which of them are valid.
  std::vector<std::int32_t> credible;
  std::vector<Peak> measured;
  std::vector<std::uint8_t> measured_ok;
  std::vector<std::int32_t> kept_row;
  std::vector<extraction::HeldSamples> kept_held;
  std::vector<float> kept;  // rows of samples_per_ray
  std::size_t kept_rows = 0;

  // A row of `kept` for the held samples of the current ray (it grows to the most rays
  // with several candidates a frame has shown, then never allocates).
  std::int32_t keep(std::size_t samples_per_ray, const extraction::HeldSamples& held) {
    const std::size_t row = kept_rows++;
    if (kept.size() < kept_rows * samples_per_ray) kept.resize(kept_rows * samples_per_ray);
    const std::size_t at = row * samples_per_ray;
    for (int i = 0; i < held.count; ++i) {
      const auto [a, b] = held.range[static_cast<std::size_t>(i)];
      std::copy(samples.begin() + a, samples.begin() + b + 1,
                kept.begin() + static_cast<std::ptrdiff_t>(at) + a);
    }
    return static_cast<std::int32_t>(row);
  }

  void reserve(std::size_t rays, std::size_t samples_per_ray, std::size_t cells) {
    const auto grow = [](auto& v, std::size_t n) {
      if (v.size() < n) v.resize(n);
    };
    grow(bins, rays);
    grow(lo, rays);
    grow(hi, rays);
    grow(choice, rays);
    grow(credible, rays);
    grow(runs, rays * kCandidates);
    grow(measured, rays);
    grow(measured_ok, rays);
    grow(kept_row, rays);
    grow(kept_held, rays);
    table.per_ray = kCandidates;
    table.reserve(rays);
    for (auto* v : {&samples, &background, &prefix, &suffix}) grow(*v, samples_per_ray);
    grow(cell_max, cells);
    grow(cell_floor, cells);
    grow(row_floor, cells);
    grow(bright, cells);
  }
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// bg[i] = max(min x[i - w .. i], min x[i .. i + w]) for i in [i0, i1], windows clipped to
// [0, n) (van Herk / Gil-Werman: three passes whatever w). Only [i0, i1] is written, so
// what an earlier group of a ray wrote stays exact. An AVX2 clone where the CPU has it
// (the same minima and maxima, twice the lanes).
[[gnu::target_clones("avx2", "default")]] void sliding_background(const float* x, int n, int w, int i0,
                                                                  int i1, float* pre, float* suf, float* bg) {
  const int span = w + 1;
  for (int b = 0; b < n; b += span) {  // blocks of w + 1: running minima from either end
    const int e = std::min(b + span, n) - 1;
    pre[b] = x[b];
    for (int i = b + 1; i <= e; ++i) pre[i] = std::min(pre[i - 1], x[i]);
    suf[e] = x[e];
    for (int i = e - 1; i >= b; --i) suf[i] = std::min(suf[i + 1], x[i]);
  }
  // Within w of the ends a window is clipped. Near the far end the right-hand minimum is
  // taken over the whole last block, reaching left of i: the background there is the lower
  // one, so a run that nears the end of the ray reaches it and is dropped as cut off.
  const auto clipped = [&](int i) {
    const float left = i >= w ? std::min(suf[i - w], pre[i]) : pre[i];
    const float right = i + w < n ? std::min(suf[i], pre[i + w]) : std::min(suf[i], pre[n - 1]);
    return std::max(left, right);
  };
  for (int i = i0; i <= std::min(i1, w - 1); ++i) bg[i] = clipped(i);
  const int hi = std::min(i1, n - 1 - w);
  for (int i = std::max(i0, w); i <= hi; ++i)
    bg[i] = std::max(std::min(suf[i - w], pre[i]), std::min(suf[i], pre[i + w]));
  for (int i = std::max({i0, w, n - w}); i <= i1; ++i) bg[i] = clipped(i);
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

  // The pixels worth scanning: cells that can lift a sample of an in-fan ray between
  // r_min and r_max above the threshold. in_fan_prefix[j] counts in-fan rays below j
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
  cells_x_ = (width + kCellCols - 1) / kCellCols;
  bands_ = (height + kCellRows - 1) / kCellRows;
  for (int band = 0; band < bands_ && samples_ > 0; ++band) {
    const int v0 = band * kCellRows;
    const int v1 = std::min(v0 + kCellRows, height) - 1;
    for (int c = 0; c < cells_x_; ++c) {
      const int u0 = c * kCellCols;
      const int u1 = std::min(u0 + kCellCols, width) - 1;
      const Reach reach =
          reach_of_rect(static_cast<float>(u0 - cx), static_cast<float>(u1 - cx), static_cast<float>(v0 - cy),
                        static_cast<float>(v1 - cy), rays_total_);
      if (reach.r_hi < r_in || reach.r_lo > r_out || !any_in_fan(reach)) continue;
      if (!cell_runs_.empty() && cell_runs_.back().band == band && cell_runs_.back().end == c) {
        ++cell_runs_.back().end;
      } else {
        cell_runs_.push_back({band, c, c + 1});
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
    // The background found for the run's samples is local_background's but near the far end.
    const int mid = (run.max_first + run.max_last) / 2;
    run.base = mid + w < scan.k_end ? bg[mid] : local_background(ray, mid, w);
    keep_highest(peaks, run);
  };
  std::uint64_t bins = scan.bins;
  int next = scan.k_begin;  // first sample not yet classified
  while (bins != 0) {
    // One group of consecutive candidate bins; everything between groups is background.
    const int b0 = std::countr_zero(bins);
    const int b1 = b0 + std::countr_one(bins >> b0);  // one past the group
    bins = b1 >= 64 ? 0 : bins & (~0ULL << b1);
    const int ka = std::max({b0 * scan.bin, scan.k_begin, extraction::ceil_to_int(scan.lo)});
    const int kb = std::min({b1 * scan.bin, scan.k_end, extraction::floor_to_int(scan.hi) + 1}) - 1;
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
    sliding_background(&tmp.samples[static_cast<std::size_t>(ea)], eb - ea + 1, w, ka - ea, kb - ea,
                       tmp.prefix.data(), tmp.suffix.data(), &tmp.background[static_cast<std::size_t>(ea)]);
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

// 16 bytes of pixels as one vector (GCC's vector extensions: packed max and min on any target).
template <typename P>
struct Lanes {
  using V [[gnu::vector_size(16)]] = P;
  static constexpr int kCount = 16 / sizeof(P);
  static V load(const P* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static V max(V a, V b) { return a > b ? a : b; }
  static V min(V a, V b) { return a < b ? a : b; }
};

// The largest (smallest) of a vector's lanes, folding its halves onto each other: log2
// steps of packed max (min) instead of one step a lane.
template <bool Max, typename P, int N, typename V>
P fold(V v) {
  if constexpr (N == 1) {
    return v[0];
  } else {
    using H [[gnu::vector_size(N / 2 * sizeof(P))]] = P;
    H lo;
    H hi;
    std::memcpy(&lo, &v, sizeof lo);
    std::memcpy(&hi, reinterpret_cast<const std::uint8_t*>(&v) + sizeof lo, sizeof hi);
    return fold<Max, P, N / 2>(Max ? (lo > hi ? lo : hi) : (lo < hi ? lo : hi));
  }
}

// Maximum and floor of one cell, its top-left pixel at `p`: per lane over the rows first,
// then across the lanes. The floor is the least of the lanes' second smallest values, so
// that a dead pixel does not pull a cell's background to 0. A cell narrower than
// kCellCols (the image's last column of cells) is read pixel by pixel.
template <typename P>
void cell_range(const P* p, std::ptrdiff_t stride, int rows, int cols, std::uint16_t& hi,
                std::uint16_t& floor) {
  const auto row = [&](int r) {
    return reinterpret_cast<const P*>(reinterpret_cast<const std::uint8_t*>(p) + r * stride);
  };
  if (cols < kCellCols || rows < 2) {
    P h = p[0];
    P least = std::numeric_limits<P>::max();
    P second = least;
    for (int r = 0; r < rows; ++r) {
      for (int k = 0; k < cols; ++k) {
        const P v = row(r)[k];
        h = std::max(h, v);
        second = std::min(second, std::max(least, v));
        least = std::min(least, v);
      }
    }
    hi = h;
    floor = rows * cols > 1 ? second : least;
    return;
  }
  using L = Lanes<P>;
  constexpr int kVectors = kCellCols / L::kCount;
  std::array<typename L::V, kVectors> mx;
  std::array<typename L::V, kVectors> least;
  std::array<typename L::V, kVectors> second;
  for (int j = 0; j < kVectors; ++j) {
    const typename L::V a = L::load(row(0) + j * L::kCount);
    const typename L::V b = L::load(row(1) + j * L::kCount);
    mx[j] = second[j] = L::max(a, b);
    least[j] = L::min(a, b);
  }
  for (int r = 2; r < rows; ++r) {
    for (int j = 0; j < kVectors; ++j) {
      const typename L::V v = L::load(row(r) + j * L::kCount);
      mx[j] = L::max(mx[j], v);
      second[j] = L::min(second[j], L::max(least[j], v));
      least[j] = L::min(least[j], v);
    }
  }
  for (int j = 1; j < kVectors; ++j) {
    mx[0] = L::max(mx[0], mx[j]);
    second[0] = L::min(second[0], second[j]);
  }
  hi = fold<true, P, L::kCount>(mx[0]);
  floor = fold<false, P, L::kCount>(second[0]);
}

// bright[i] = 1 where hi[i] > min(up[i], at[i], down[i]) + dark: the cells of a run whose
// maximum stands above the least floor around them by the threshold. One vectorised pass:
// tested cell by cell, each cost two branches (on a lit frame most cells are above `dark`).
[[gnu::target_clones("avx2", "default")]] void bright_cells(const std::uint16_t* hi, const std::uint16_t* up,
                                                            const std::uint16_t* at,
                                                            const std::uint16_t* down, int n, int dark,
                                                            std::uint8_t* bright) {
  for (int i = 0; i < n; ++i) {
    const int low = std::min(std::min(up[i], at[i]), down[i]);
    bright[i] = hi[i] > low + dark ? 1 : 0;
  }
}

// The pixels of a candidate cell that can be a line's.
struct Box {
  int u0 = 0;
  int u1 = -1;  // u1 < u0: none
  int v0 = 0;
  int v1 = -1;
};

// The pixels of a frame as the candidate scan's tests read them; Clamped for cells within
// kBumpReach of the image's border (every other cell reads them directly).
template <typename P, bool Clamped>
struct Neighbourhood {
  const Pixels<P>& px;

  int at(int u, int v) const {
    if constexpr (Clamped) return px.row(std::clamp(v, 0, px.height - 1))[std::clamp(u, 0, px.width - 1)];
    return px.row(v)[u];
  }
  // Not alone: a 4-neighbour keeps 30 % of its height above `base` (extraction::backed_by).
  bool backed(int u, int v, int value, int base) const {
    const int best = std::max({at(u - 1, v), at(u + 1, v), at(u, v - 1), at(u, v + 1)});
    return extraction::backed_by(best, value, base);
  }
  // Stands out of the pixels kBumpReach away on both sides along its row or its column,
  // as a line's crest does: a lamp's soft edge, a gradient or the rim of the mirror's
  // image rises on one side only.
  bool stands_out(int u, int v, int value, float margin) const {
    const int along_row = value - std::max(at(u - kBumpReach, v), at(u + kBumpReach, v));
    const int along_column = value - std::max(at(u, v - kBumpReach), at(u, v + kBumpReach));
    return static_cast<float>(std::max(along_row, along_column)) > margin;
  }
};

// One candidate cell [u0, u_end) x [v0, v_end) as candidate_box sees it.
struct CellTest {
  int u0 = 0;
  int u_end = 0;
  int v0 = 0;
  int v_end = 0;
  int hi = 0;     // the cell's brightest pixel
  int level = 0;  // counted pixels are above it ...
  int base = 0;   // ... and backed above this background
  float margin = 0;
};

// Bit j set where p[j] > level (Above) or p[j] == level, for j < cols <= kCellCols;
// branch-free, so a cell's noisy pixels cost no mispredicted branches. A whole cell's
// width is one or two vector compares where SSE2 is there.
template <bool Above, typename P>
std::uint32_t lane_mask(const P* p, int cols, int level) {
#if defined(__SSE2__)
  if (cols == kCellCols) {
    const auto load = [](const P* q) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(q)); };
    if constexpr (sizeof(P) == 1) {
      if (Above && level >= 255) return 0;
      const __m128i x = load(p);
      const __m128i hit =
          Above ? _mm_cmpeq_epi8(_mm_max_epu8(x, _mm_set1_epi8(static_cast<char>(level + 1))), x)
                : _mm_cmpeq_epi8(x, _mm_set1_epi8(static_cast<char>(level)));
      return static_cast<std::uint32_t>(_mm_movemask_epi8(hit));
    } else {
      // No unsigned 16-bit compare in SSE2: flip the sign bits and compare signed.
      const __m128i flip = _mm_set1_epi16(static_cast<short>(0x8000));
      const __m128i l = _mm_xor_si128(_mm_set1_epi16(static_cast<short>(level)), flip);
      const auto half = [&](const P* q) {
        const __m128i x = _mm_xor_si128(load(q), flip);
        return Above ? _mm_cmpgt_epi16(x, l) : _mm_cmpeq_epi16(x, l);
      };
      return static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_packs_epi16(half(p), half(p + 8))));
    }
  }
#endif
  std::uint32_t m = 0;
  for (int j = 0; j < cols; ++j) {
    const bool hit = Above ? p[j] > level : p[j] == level;
    m |= static_cast<std::uint32_t>(hit) << j;
  }
  return m;
}

// The part of a cell that can lift a sample of a line: the bounding box of its pixels
// above `level` that are backed (counted), or none (u1 < u0) when its brightest counted
// pixel, the crest, does not stand out (by half the threshold: room for the noise of
// single pixels). Most cells that are no candidate (a lamp, the rim, a gradient) are told
// by their brightest pixel alone; when that pixel is backed it is the crest, and only
// the box is left to find.
template <typename P, bool Clamped>
Box candidate_box(const Neighbourhood<P, Clamped>& n, const CellTest& cell) {
  Box box{std::numeric_limits<int>::max(), -1, std::numeric_limits<int>::max(), -1};
  const int cols = cell.u_end - cell.u0;
  bool crest_known = false;
  for (int v = cell.v0; v < cell.v_end; ++v) {
    const std::uint32_t at = lane_mask<false>(n.px.row(v) + cell.u0, cols, cell.hi);
    if (at == 0) continue;
    const int u = cell.u0 + std::countr_zero(at);
    if (!n.backed(u, v, cell.hi, cell.base)) break;  // a hot pixel: the crest is sought
    if (!n.stands_out(u, v, cell.hi, cell.margin)) return box;
    crest_known = true;
    break;
  }
  int top = -1;
  int top_u = 0;
  int top_v = 0;
  for (int v = cell.v0; v < cell.v_end; ++v) {
    const P* row = n.px.row(v);
    const auto backed = [&](int j) { return n.backed(cell.u0 + j, v, row[cell.u0 + j], cell.base); };
    // A row's first and last counted pixels (above the level, backed) bound the box;
    // between them only the crest is sought.
    std::uint32_t m = lane_mask<true>(row + cell.u0, cols, cell.level);
    while (m != 0 && !backed(std::countr_zero(m))) m &= m - 1;
    if (m == 0) continue;
    while (!backed(31 - std::countl_zero(m))) m &= ~(1U << (31 - std::countl_zero(m)));
    const int first = cell.u0 + std::countr_zero(m);
    const int last = cell.u0 + 31 - std::countl_zero(m);
    box.u0 = std::min(box.u0, first);
    box.u1 = std::max(box.u1, last);
    box.v0 = std::min(box.v0, v);
    box.v1 = v;
    if (crest_known) continue;
    for (; m != 0; m &= m - 1) {
      const int u = cell.u0 + std::countr_zero(m);
      if (row[u] > top && (u == first || u == last || n.backed(u, v, row[u], cell.base))) {
        top = row[u];
        top_u = u;
        top_v = v;
      }
    }
  }
  if (!crest_known && top >= 0 && !n.stands_out(top_u, top_v, top, cell.margin)) box.u1 = -1;
  return box;
}

}  // namespace

// The candidate scan (docs/extraction.md, "Finding the peak"): every cell's maximum and
// minimum in one pass over the pixels that can touch an in-fan sample, then a cell is a
// candidate when its maximum exceeds the least minimum of the 3 x 3 cells around it by
// more than the threshold; the rays passing near a candidate get its radial bins marked.
// Returns false when so many cells are candidates that every ray is better sampled whole.
template <typename P>
bool Extractor::scan(const FrameView& frame) const {
  Scratch& tmp = scratch();
  const Pixels<P> px{frame.data, frame.stride, frame.width, frame.height};
  const float threshold = static_cast<float>(sensor_.extraction.threshold);
  // A peak stands above its background by the threshold, so above the threshold itself.
  const auto dark = static_cast<int>(std::floor(threshold));
  const auto cells = static_cast<std::size_t>(cells_x_) * static_cast<std::size_t>(bands_);
  // Cells not scanned take no part: no maximum, and a floor that never is the least.
  std::fill_n(tmp.cell_max.begin(), cells, 0);
  std::fill_n(tmp.cell_floor.begin(), cells, std::numeric_limits<std::uint16_t>::max());
  for (const CellRun& run : cell_runs_) {
    const int v0 = run.band * kCellRows;
    const int rows = std::min(kCellRows, frame.height - v0);
    const P* row = px.row(v0);
    const std::size_t at = static_cast<std::size_t>(run.band) * static_cast<std::size_t>(cells_x_);
    for (int c = run.begin; c < run.end; ++c) {
      const int u0 = c * kCellCols;
      cell_range(row + u0, frame.stride, rows, std::min(kCellCols, frame.width - u0),
                 tmp.cell_max[at + static_cast<std::size_t>(c)],
                 tmp.cell_floor[at + static_cast<std::size_t>(c)]);
    }
  }
  // A cell's background is the least floor of the 3 x 3 cells around it: first across
  // (the ends apart, so that the middle vectorises).
  const auto nx = static_cast<std::size_t>(cells_x_);
  for (std::size_t i = 0; i < cells; i += nx) {
    const std::uint16_t* f = &tmp.cell_floor[i];
    std::uint16_t* r = &tmp.row_floor[i];
    r[0] = std::min(f[0], f[nx > 1 ? 1 : 0]);
    for (std::size_t c = 1; c + 1 < nx; ++c) r[c] = std::min(std::min(f[c - 1], f[c]), f[c + 1]);
    if (nx > 1) r[nx - 1] = std::min(f[nx - 2], f[nx - 1]);
  }

  const std::size_t budget = 4 * rays_.size() + 256;
  std::size_t candidates = 0;
  const float cx = static_cast<float>(sensor_.center.x());
  const float cy = static_cast<float>(sensor_.center.y());
  const BinMap bins{slot_,    rays_.size(), rays_total_,
                    samples_, bin_samples_, static_cast<float>(sensor_.extraction.r_min)};
  // A crest stands out of the pixels kBumpReach away on both sides along its row (one of
  // them in its own cell) or its column (in the cells above and below an interior cell):
  // where those cells hold no pixel that low, no pixel of the cell can. The floors are
  // second smallest values, so a lone dead pixel does not count; a cell not scanned might.
  const float margin = 0.5F * threshold;
  const auto may_stand_out = [&](std::size_t cell, std::size_t above, std::size_t below, int hi) {
    const float bar = static_cast<float>(hi) - margin;
    const auto low_enough = [&](std::uint16_t floor) {
      return floor == std::numeric_limits<std::uint16_t>::max() || static_cast<float>(floor) < bar;
    };
    return static_cast<float>(tmp.cell_floor[cell]) < bar ||
           (low_enough(tmp.cell_floor[above]) && low_enough(tmp.cell_floor[below]));
  };
  const Neighbourhood<P, true> near_border{px};
  const Neighbourhood<P, false> inside{px};
  for (const CellRun& run : cell_runs_) {
    const std::size_t at = static_cast<std::size_t>(run.band) * nx;
    const std::size_t up = run.band > 0 ? at - nx : at;
    const std::size_t down = run.band + 1 < bands_ ? at + nx : at;
    const auto b = static_cast<std::size_t>(run.begin);
    const int n = run.end - run.begin;
    bright_cells(&tmp.cell_max[at + b], &tmp.row_floor[up + b], &tmp.row_floor[at + b],
                 &tmp.row_floor[down + b], n, dark, tmp.bright.data());
    for (int i = 0; i < n; ++i) {
      if (i + 8 <= n) {  // most cells are not bright: skipped eight at a time
        std::uint64_t eight = 0;
        std::memcpy(&eight, &tmp.bright[static_cast<std::size_t>(i)], sizeof eight);
        if (eight == 0) {
          i += 7;
          continue;
        }
      }
      if (tmp.bright[static_cast<std::size_t>(i)] == 0) continue;
      const int c = run.begin + i;
      const auto k = static_cast<std::size_t>(c);
      const int hi = tmp.cell_max[at + k];
      const int low = std::min({tmp.row_floor[up + k], tmp.row_floor[at + k], tmp.row_floor[down + k]});
      const int level = low + dark;  // pixel > level <=> above low + threshold (low is whole)
      CellTest cell{c * kCellCols, 0, run.band * kCellRows, 0, hi, level, low, margin};
      cell.u_end = std::min(cell.u0 + kCellCols, frame.width);
      cell.v_end = std::min(cell.v0 + kCellRows, frame.height);
      const bool interior = cell.u0 >= kBumpReach && cell.u_end + kBumpReach <= frame.width &&
                            cell.v0 >= kBumpReach && cell.v_end + kBumpReach <= frame.height;
      if (interior && !may_stand_out(at + k, up + k, down + k, hi)) continue;  // a lamp, a gradient
      const Box box = interior ? candidate_box(inside, cell) : candidate_box(near_border, cell);
      if (box.u1 < box.u0) continue;  // hot pixels, edges
      if (++candidates > budget) return false;
      mark_rays(reach_of_rect(static_cast<float>(box.u0) - cx, static_cast<float>(box.u1) - cx,
                              static_cast<float>(box.v0) - cy, static_cast<float>(box.v1) - cy, rays_total_),
                bins, tmp);
    }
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
  tmp.reserve(n_fan, static_cast<std::size_t>(samples_),
              static_cast<std::size_t>(cells_x_) * static_cast<std::size_t>(bands_));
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
  const auto measured = [&](std::size_t s, RaySamples<P>& ray, const RayPeaks& peaks, const Run& run,
                            Peak& peak) {
    peak = Peak{};
    peak.ray = rays_[s];
    peak.ambiguous = peaks.credible > 1;
    Run mended;
    return extraction::measure(ray, extraction::hot_crest(ray, run, mended) ? mended : run, mp, peak);
  };

  // Per ray: the candidate bins sampled, the peaks found; one selected and measured, or,
  // under continuity, a lone candidate measured while its samples are at hand, and the
  // samples of a ray with several kept until every ray's candidates are known and one is
  // chosen (a reflection, a glint or a lamp's edge is never measured).
  tmp.kept_rows = 0;
  for (std::size_t s = 0; s < n_fan; ++s) {
    RayPeaks peaks{&tmp.runs[s * kCandidates], 0, 0};
    tmp.table.count[s] = 0;
    if (tmp.bins[s] == 0) continue;
    const RayGeometry& g = geometry_[s];
    RaySamples<P> ray(px, tmp.samples.data(), cx, cy, r_min, g.cos_phi, g.sin_phi, g.k_begin, g.k_end);
    find_peaks(ray, RayScan{tmp.bins[s], tmp.lo[s], tmp.hi[s], bin_samples_, g.k_begin, g.k_end}, threshold,
               w, options_.min_separation, tmp, peaks);
    if (!continuity) {
      if (peaks.credible == 0) continue;
      const Run* run = select_run(peaks, options_.selection);
      if (options_.keep_rejected) add_rejected(out, rays_[s], peaks, run, r_min);
      Peak peak;
      if (run != nullptr && measured(s, ray, peaks, *run, peak)) out.peaks.push_back(peak);
      continue;
    }
    tmp.table.count[s] = peaks.kept;
    tmp.credible[s] = peaks.credible;
    for (int i = 0; i < peaks.kept; ++i) {
      const std::size_t at = s * kCandidates + static_cast<std::size_t>(i);
      tmp.table.position[at] = peaks.runs[i].position;
      tmp.table.height[at] = peaks.runs[i].height;
    }
    tmp.kept_row[s] = -1;
    if (peaks.kept == 1) {
      tmp.measured_ok[s] = measured(s, ray, peaks, peaks.runs[0], tmp.measured[s]) ? 1 : 0;
    } else if (peaks.kept > 1) {
      tmp.kept_held[s] = ray.held();
      tmp.kept_row[s] = tmp.keep(static_cast<std::size_t>(samples_), ray.held());
    }
  }
  if (!continuity) return;
  std::copy(rays_.begin(), rays_.end(), tmp.table.ray.begin());
  extraction::choose_by_continuity(tmp.table, n_fan, kContinuityStep, tmp.choice);
  for (std::size_t s = 0; s < n_fan; ++s) {
    if (tmp.table.count[s] == 0) continue;
    const std::int32_t choice = tmp.choice[s];
    const RayPeaks peaks{&tmp.runs[s * kCandidates], tmp.table.count[s], tmp.credible[s]};
    if (options_.keep_rejected)
      add_rejected(out, rays_[s], peaks, choice < 0 ? nullptr : &peaks.runs[choice], r_min);
    if (choice < 0) continue;
    if (tmp.kept_row[s] < 0) {
      if (tmp.measured_ok[s]) out.peaks.push_back(tmp.measured[s]);
      continue;
    }
    const RayGeometry& g = geometry_[s];
    float* row =
        tmp.kept.data() + static_cast<std::size_t>(tmp.kept_row[s]) * static_cast<std::size_t>(samples_);
    RaySamples<P> ray(px, row, cx, cy, r_min, g.cos_phi, g.sin_phi, g.k_begin, g.k_end);
    ray.adopt(tmp.kept_held[s]);
    Peak peak;
    if (measured(s, ray, peaks, peaks.runs[choice], peak)) out.peaks.push_back(peak);
  }
}

template void Extractor::extract_typed<std::uint8_t>(const FrameView&, Profile&) const;
template void Extractor::extract_typed<std::uint16_t>(const FrameView&, Profile&) const;

}  // namespace omniprof
