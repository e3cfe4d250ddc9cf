// SPDX-License-Identifier: BSD-3-Clause
#include "peak_continuity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <utility>

namespace omniprof::extraction {
namespace {

// Rays a chain may bridge (a dark, speckled stretch loses the line on a few), and how far
// it may move over them: `step` to the next ray, 1 px a ray more across a gap.
constexpr int kMaxGap = 24;
constexpr float kGapSlope = 1.0F;
// Chosen rays each side that vouch for where the line runs (their median position).
constexpr int kWitnesses = 3;
// A reflection's radial offset from its line, samples: at least kMinOffset (nearer is the
// line's own width), at most kMaxOffset, seen on kMinReflectedRays rays of a frame, and
// matched within kOffsetTolerance.
constexpr int kMinOffset = 4;
constexpr int kMaxOffset = 64;
constexpr int kMinReflectedRays = 20;
constexpr float kOffsetTolerance = 2.0F;
// The chain a line under its reflection must be on, and the neighbouring rays that must
// show the pair, rays (a piece of line, not a glint).
constexpr int kMinLineRays = 5;
// The longest piece of other peaks a line may be covered by, rays (glints, a reflection's
// piece at a break).
constexpr std::size_t kMaxCovered = 8;
// The longest piece beyond the end of a line that drop_loose_end judges, rays.
constexpr std::size_t kMaxLooseEnd = 2;
// Sweeps of the stray test: a stray's neighbours may be strays themselves.
constexpr int kStraySweeps = 3;

// Where the chosen line runs on one side of slot s: the median position of the nearest
// kWitnesses chosen slots (so one stray reflection cannot mislead it) and how many rays away.
struct Witness {
  float position = 0;
  std::int32_t rays = 0;
  bool found = false;
};

Witness witness(const CandidateTable& t, std::size_t slots, const std::vector<std::int32_t>& choice,
                std::size_t s, int dir) {
  std::array<std::pair<float, std::int32_t>, kWitnesses> seen{};
  int n = 0;
  for (std::ptrdiff_t q = static_cast<std::ptrdiff_t>(s) + dir;
       q >= 0 && q < static_cast<std::ptrdiff_t>(slots) && n < kWitnesses; q += dir) {
    const auto qs = static_cast<std::size_t>(q);
    const std::int32_t rays = std::abs(t.ray[qs] - t.ray[s]);
    if (rays > kMaxGap) break;
    if (choice[qs] < 0) continue;
    seen[static_cast<std::size_t>(n++)] = {
        t.position[qs * static_cast<std::size_t>(t.per_ray) + static_cast<std::size_t>(choice[qs])], rays};
  }
  if (n < kWitnesses) return {};
  std::sort(seen.begin(), seen.end());
  return {seen[1].first, seen[1].second, true};
}

// A choice both sides' lines disagree with, where they agree with each other, is a stray
// (a reflection on a ray that lost the line): the ray takes its candidate on their line, or none.
// Returns whether a choice changed.
bool drop_strays(const CandidateTable& t, std::size_t slots, float step, std::vector<std::int32_t>& choice) {
  const auto tolerance = [&](std::int32_t rays) { return step + kGapSlope * static_cast<float>(rays - 1); };
  bool changed = false;
  for (std::size_t s = 0; s < slots; ++s) {
    if (choice[s] < 0) continue;
    const Witness l = witness(t, slots, choice, s, -1);
    const Witness r = witness(t, slots, choice, s, +1);
    if (!l.found || !r.found || std::abs(l.position - r.position) > tolerance(l.rays + r.rays)) continue;
    const auto fits = [&](int a) {
      const float p = t.position[s * static_cast<std::size_t>(t.per_ray) + static_cast<std::size_t>(a)];
      return std::abs(p - l.position) <= tolerance(l.rays) || std::abs(p - r.position) <= tolerance(r.rays);
    };
    if (fits(choice[s])) continue;
    choice[s] = -1;
    for (int a = 0; a < t.count[s]; ++a) {
      if (fits(a)) choice[s] = a;
    }
    changed = true;
  }
  return changed;
}

// A piece of a ray or two beyond the end of a line, right next to it but off it, with no
// line beyond (the first rays of the fan, a gap): a glint, not the line's start; dropped.
// `edge` is the piece's slot next to the line's nearest choice `line`.
void drop_loose_end(const CandidateTable& t, float step, std::size_t first, std::size_t end,
                    const Witness& line, std::size_t edge, std::vector<std::int32_t>& choice) {
  const auto at = [&](std::size_t s, std::int32_t a) {
    return t.position[s * static_cast<std::size_t>(t.per_ray) + static_cast<std::size_t>(a)];
  };
  if (line.rays != 1 || std::abs(at(edge, choice[edge]) - line.position) <= step) return;
  for (std::size_t q = first; q < end; ++q) choice[q] = -1;
}

// The nearest chosen slot on one side of slot s.
Witness nearest_choice(const CandidateTable& t, std::size_t slots, const std::vector<std::int32_t>& choice,
                       std::size_t s, int dir) {
  for (std::ptrdiff_t q = static_cast<std::ptrdiff_t>(s) + dir;
       q >= 0 && q < static_cast<std::ptrdiff_t>(slots); q += dir) {
    const auto qs = static_cast<std::size_t>(q);
    const std::int32_t rays = std::abs(t.ray[qs] - t.ray[s]);
    if (rays > kMaxGap) break;
    if (choice[qs] >= 0)
      return {t.position[qs * static_cast<std::size_t>(t.per_ray) + static_cast<std::size_t>(choice[qs])],
              rays, true};
  }
  return {};
}

// A short piece of chosen peaks (a glint, a reflection) that the lines on both sides
// agree on skipping, while every ray of it holds a candidate on their line: the line is
// there, behind the brighter spot, and those rays take it. A piece of another surface
// (an object in front of the wall) hides the line and stays. The nearest choices speak
// for the sides: the line being on every ray of the piece is the test that matters.
void take_covered_lines(const CandidateTable& t, std::size_t slots, float step,
                        std::vector<std::int32_t>& choice) {
  const auto k = static_cast<std::size_t>(t.per_ray);
  const auto at = [&](std::size_t s, std::int32_t a) {
    return t.position[s * k + static_cast<std::size_t>(a)];
  };
  const auto tolerance = [&](std::int32_t rays) { return step + kGapSlope * static_cast<float>(rays - 1); };
  std::array<std::int32_t, kMaxCovered> line{};
  for (std::size_t s = 0; s < slots; ++s) {
    if (choice[s] < 0) continue;
    std::size_t e = s + 1;  // the piece: choices continuing each other on neighbouring rays
    while (e < slots && choice[e] >= 0 && t.ray[e] - t.ray[e - 1] == 1 &&
           std::abs(at(e, choice[e]) - at(e - 1, choice[e - 1])) <= step)
      ++e;
    const std::size_t n = e - s;
    const Witness l = nearest_choice(t, slots, choice, s, -1);
    const Witness r = nearest_choice(t, slots, choice, e - 1, +1);
    const std::size_t piece = s;
    s = e - 1;
    if (n <= kMaxLooseEnd && l.found != r.found) {
      drop_loose_end(t, step, piece, e, l.found ? l : r, l.found ? piece : e - 1, choice);
      continue;
    }
    if (n < 2 || n > kMaxCovered || !l.found || !r.found) continue;
    const auto span = static_cast<float>(l.rays + r.rays + t.ray[e - 1] - t.ray[piece]);
    if (std::abs(l.position - r.position) > tolerance(l.rays + r.rays) ||
        std::abs(at(piece, choice[piece]) - l.position) <= tolerance(l.rays) ||
        std::abs(at(e - 1, choice[e - 1]) - r.position) <= tolerance(r.rays))
      continue;
    bool covered = true;
    for (std::size_t q = piece; q < e && covered; ++q) {
      const auto from_left = static_cast<float>(l.rays + t.ray[q] - t.ray[piece]);
      const float expected = l.position + (r.position - l.position) * from_left / span;
      line[q - piece] = -1;
      for (std::int32_t a = 0; a < t.count[q]; ++a) {
        if (std::abs(at(q, a) - expected) <= step) line[q - piece] = a;
      }
      covered = line[q - piece] >= 0;
    }
    if (!covered) continue;
    for (std::size_t q = piece; q < e; ++q) choice[q] = line[q - piece];
  }
}

// Longest chain ending at each candidate, walking the slots in direction dir (+1 or -1).
void chain_lengths(CandidateTable& t, std::size_t slots, float step, int dir,
                   std::vector<std::int32_t>& len) {
  const auto n = static_cast<std::ptrdiff_t>(slots);
  const int k = t.per_ray;
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::ptrdiff_t s = dir > 0 ? i : n - 1 - i;
    for (int a = 0; a < t.count[static_cast<std::size_t>(s)]; ++a) {
      const std::size_t ca = static_cast<std::size_t>(s * k + a);
      std::int32_t best = 0;
      // The nearest earlier slot holding a close candidate continues the chain.
      for (int d = 1; d <= kMaxGap && best == 0; ++d) {
        const std::ptrdiff_t q = s - dir * d;
        if (q < 0 || q >= n) break;
        const std::int32_t rays_apart =
            std::abs(t.ray[static_cast<std::size_t>(s)] - t.ray[static_cast<std::size_t>(q)]);
        if (rays_apart > kMaxGap) break;
        for (int b = 0; b < t.count[static_cast<std::size_t>(q)]; ++b) {
          const std::size_t cb = static_cast<std::size_t>(q * k + b);
          if (std::abs(t.position[ca] - t.position[cb]) <=
              step + kGapSlope * static_cast<float>(rays_apart - 1)) {
            best = std::max(best, len[cb]);
          }
        }
      }
      len[ca] = best + 1;
    }
  }
}

// From a ray that took its line instead of the reflection, the neighbouring rays in
// direction dir that chose the same reflection take the line too, where it continues
// from ray to ray, brighter or not (speckle and dark stretches dim a line below its
// reflection for a ray or a few).
void spread_along_line(const CandidateTable& t, std::size_t slots, float step, int mode, std::size_t from,
                       int dir, std::vector<std::int32_t>& choice) {
  const auto k = static_cast<std::size_t>(t.per_ray);
  const auto at = [&](std::size_t s, std::int32_t a) {
    return t.position[s * k + static_cast<std::size_t>(a)];
  };
  for (auto q = static_cast<std::ptrdiff_t>(from) + dir; q >= 0 && q < static_cast<std::ptrdiff_t>(slots);
       q += dir) {
    const auto qs = static_cast<std::size_t>(q);
    const auto ps = static_cast<std::size_t>(q - dir);
    if (choice[qs] < 0 || choice[ps] < 0 || std::abs(t.ray[qs] - t.ray[ps]) != 1) return;
    const float line = at(ps, choice[ps]);
    const float chosen = at(qs, choice[qs]);
    if (std::abs(chosen - line) <= step) return;  // on the line already
    std::int32_t found = -1;
    for (std::int32_t a = 0; a < t.count[qs]; ++a) {
      if (a != choice[qs] && std::abs(at(qs, a) - chosen + static_cast<float>(mode)) <= kOffsetTolerance &&
          std::abs(at(qs, a) - line) <= step)
        found = a;
    }
    if (found < 0) return;
    choice[qs] = found;
  }
}

// The mode of the offsets from the chosen candidates to the others, samples; 0 when
// fewer than kMinReflectedRays rays show it.
int reflection_offset(const CandidateTable& t, std::size_t slots, const std::vector<std::int32_t>& choice) {
  std::array<int, 2 * kMaxOffset + 1> votes{};
  const auto k = static_cast<std::size_t>(t.per_ray);
  for (std::size_t s = 0; s < slots; ++s) {
    if (choice[s] < 0) continue;
    const float chosen = t.position[s * k + static_cast<std::size_t>(choice[s])];
    for (int a = 0; a < t.count[s]; ++a) {
      const int off = static_cast<int>(std::lround(t.position[s * k + static_cast<std::size_t>(a)] - chosen));
      if (a != choice[s] && std::abs(off) >= kMinOffset && std::abs(off) <= kMaxOffset)
        ++votes[static_cast<std::size_t>(off + kMaxOffset)];
    }
  }
  int mode = 0;
  int best = 0;
  for (int off = -kMaxOffset + 1; off < kMaxOffset; ++off) {
    const auto i = static_cast<std::size_t>(off + kMaxOffset);
    const int n = votes[i - 1] + votes[i] + votes[i + 1];
    if (n > best) {
      best = n;
      mode = off;
    }
  }
  return best < kMinReflectedRays ? 0 : mode;
}

// t.under: per slot, the candidate brighter than the choice on a line at minus the
// reflection's offset from it, or -1.
void mark_lines_under(CandidateTable& t, std::size_t slots, int mode,
                      const std::vector<std::int32_t>& choice) {
  const auto k = static_cast<std::size_t>(t.per_ray);
  for (std::size_t s = 0; s < slots; ++s) {
    t.under[s] = -1;
    if (choice[s] < 0) continue;
    const std::size_t cc = s * k + static_cast<std::size_t>(choice[s]);
    for (int a = 0; a < t.count[s]; ++a) {
      const std::size_t ca = s * k + static_cast<std::size_t>(a);
      if (a != choice[s] && t.height[ca] > t.height[cc] && t.left[ca] + t.right[ca] - 1 >= kMinLineRays &&
          std::abs(t.position[ca] - t.position[cc] + static_cast<float>(mode)) <= kOffsetTolerance) {
        t.under[s] = a;
        break;
      }
    }
  }
}

// Whether the run of slots [s, e) marked by mark_lines_under takes its lines: a run of
// kMinLineRays neighbouring rays (a piece of line and its reflection side by side, not a
// stray pair of peaks), or one whose line goes on as the choice of the next ray (at a
// break, the reflection of the new piece of line continues the old one for a ray or a
// few); and either way only where the line goes on beyond both ends, as a candidate within
// a ray or two (a glint at the reflection's offset inside a weak line does not).
bool run_takes_its_line(const CandidateTable& t, std::size_t slots, float step, std::size_t s, std::size_t e,
                        const std::vector<std::int32_t>& choice) {
  const auto k = static_cast<std::size_t>(t.per_ray);
  const auto line = [&](std::size_t edge) {
    return t.position[edge * k + static_cast<std::size_t>(t.under[edge])];
  };
  const auto goes_on = [&](std::size_t edge, std::ptrdiff_t next) {
    if (next < 0 || next >= static_cast<std::ptrdiff_t>(slots)) return false;
    const auto q = static_cast<std::size_t>(next);
    if (choice[q] < 0 || t.under[q] >= 0 || std::abs(t.ray[q] - t.ray[edge]) != 1) return false;
    return std::abs(t.position[q * k + static_cast<std::size_t>(choice[q])] - line(edge)) <= step;
  };
  const auto continues = [&](std::size_t edge, int dir) {
    for (int d = 1; d <= 2; ++d) {
      const std::ptrdiff_t q = static_cast<std::ptrdiff_t>(edge) + dir * d;
      if (q < 0 || q >= static_cast<std::ptrdiff_t>(slots)) return true;  // the fan's end
      const auto qs = static_cast<std::size_t>(q);
      if (std::abs(t.ray[qs] - t.ray[edge]) != d) return true;
      for (int a = 0; a < t.count[qs]; ++a) {
        if (std::abs(t.position[qs * k + static_cast<std::size_t>(a)] - line(edge)) <=
            step * static_cast<float>(d))
          return true;
      }
    }
    return false;
  };
  const bool long_or_joined = e - s >= static_cast<std::size_t>(kMinLineRays) ||
                              goes_on(s, static_cast<std::ptrdiff_t>(s) - 1) ||
                              goes_on(e - 1, static_cast<std::ptrdiff_t>(e));
  return long_or_joined && continues(s, -1) && continues(e - 1, +1);
}

// A secondary reflection runs at a fixed radial offset from the line over its part of the
// fan, so the offsets from the chosen candidates to the others have a mode there (the
// choices being right on nearly every ray). Where a ray's choice has another candidate at
// minus that offset and brighter, the choice is that candidate's reflection (a short piece of line whose
// reflection runs on into the next piece forms the longer chain): the ray takes the line.
void prefer_lines_to_their_reflections(CandidateTable& t, std::size_t slots, float step,
                                       std::vector<std::int32_t>& choice) {
  const int mode = reflection_offset(t, slots, choice);
  if (mode == 0) return;
  mark_lines_under(t, slots, mode, choice);
  std::size_t s = 0;
  while (s < slots) {
    if (t.under[s] < 0) {
      ++s;
      continue;
    }
    std::size_t e = s + 1;
    while (e < slots && t.under[e] >= 0 && t.ray[e] - t.ray[e - 1] == 1) ++e;
    if (run_takes_its_line(t, slots, step, s, e, choice)) {
      for (std::size_t q = s; q < e; ++q) choice[q] = t.under[q];
      spread_along_line(t, slots, step, mode, s, -1, choice);
      spread_along_line(t, slots, step, mode, e - 1, +1, choice);
    }
    s = e;
  }
}

}  // namespace

void CandidateTable::reserve(std::size_t slots) {
  const std::size_t n = slots * static_cast<std::size_t>(per_ray);
  if (ray.size() < slots) {
    ray.resize(slots);
    count.resize(slots);
    under.resize(slots);
  }
  if (position.size() < n) {
    position.resize(n);
    height.resize(n);
    left.resize(n);
    right.resize(n);
  }
}

void choose_by_continuity(CandidateTable& t, std::size_t slots, float step,
                          std::vector<std::int32_t>& choice) {
  chain_lengths(t, slots, step, +1, t.left);
  chain_lengths(t, slots, step, -1, t.right);
  for (std::size_t s = 0; s < slots; ++s) {
    std::int32_t pick = -1;
    std::int32_t best = 0;
    for (int a = 0; a < t.count[s]; ++a) {
      const std::size_t c = s * static_cast<std::size_t>(t.per_ray) + static_cast<std::size_t>(a);
      const std::int32_t length = t.left[c] + t.right[c] - 1;
      const std::size_t p = s * static_cast<std::size_t>(t.per_ray) + static_cast<std::size_t>(pick);
      if (pick < 0 || length > best || (length == best && t.height[c] > t.height[p])) {
        pick = a;
        best = length;
      }
    }
    choice[s] = pick;
  }
  for (int sweep = 0; sweep < kStraySweeps && drop_strays(t, slots, step, choice); ++sweep) {
  }
  take_covered_lines(t, slots, step, choice);
  prefer_lines_to_their_reflections(t, slots, step, choice);
}

}  // namespace omniprof::extraction
