// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/board_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "omniprof/calibration/settings_validation.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_model.hpp"

namespace omniprof {
namespace {

void mean_std(const std::vector<double>& x, double& mean, double& sd) {
  mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  sd = x.size() > 1 ? std::sqrt(ss / static_cast<double>(x.size() - 1)) : 0.0;
}

}  // namespace

BoardMeasurement measure_board(const SensorConfig& sensor, std::span<const SegmentObservation> segments,
                               const BoardMeasurementSettings& settings) {
  validate(settings);
  const SensorModel model(sensor);
  BoardMeasurement out;
  out.nominal = settings.nominal;
  for (const auto& s : segments) {
    Eigen::Vector3d p0, p1;
    try {
      p0 = model.pixel_to_point(s.ends[0]);
      p1 = model.pixel_to_point(s.ends[1]);
    } catch (const DomainError& e) {
      out.rejected.push_back({s.frame, e.what()});
      continue;
    }
    BoardSample b;
    b.frame = s.frame;
    b.side = (p1 - p0).norm();
    b.sigma = predicted_length_sigma(sensor, s);
    const Eigen::Vector2d mid = 0.5 * (p0 + p1).head<2>();
    b.distance = mid.norm();
    b.direction_deg = std::atan2(mid.y(), mid.x()) * 180.0 / std::numbers::pi;
    out.samples.push_back(b);
  }
  if (out.samples.empty()) {
    throw CalibrationError(
        "no board segment could be measured: capture frames in which the laser crosses the whole "
        "board inside the fan");
  }
  std::vector<std::size_t> order(out.samples.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return out.samples[a].direction_deg < out.samples[b].direction_deg;
  });
  // Groups grow while the next sample stays within the tolerance of the group's mean direction.
  for (std::size_t i : order) {
    const double dir = out.samples[i].direction_deg;
    if (out.directions.empty() ||
        std::abs(dir - out.directions.back().direction_deg) > settings.direction_tolerance) {
      out.directions.emplace_back();
    }
    BoardDirection& g = out.directions.back();
    g.samples.push_back(i);
    g.direction_deg += (dir - g.direction_deg) / static_cast<double>(g.samples.size());
  }
  std::vector<double> all;
  for (auto& g : out.directions) {
    std::sort(g.samples.begin(), g.samples.end(), [&](std::size_t a, std::size_t b) {
      return out.samples[a].distance < out.samples[b].distance;
    });
    std::vector<double> sides;
    for (std::size_t i : g.samples) sides.push_back(out.samples[i].side);
    g.count = sides.size();
    mean_std(sides, g.mean, g.std);
    g.mean_error = g.mean - settings.nominal;
    g.distance_min = out.samples[g.samples.front()].distance;
    g.distance_max = out.samples[g.samples.back()].distance;
    all.insert(all.end(), sides.begin(), sides.end());
  }
  mean_std(all, out.mean, out.std);
  out.mean_error = out.mean - settings.nominal;
  return out;
}

}  // namespace omniprof
