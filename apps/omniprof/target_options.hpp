// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Options shared by the commands that find target segments (calibrate params, measure board).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "number_option.hpp"
#include "omniprof/calibration/target_edges.hpp"
#include "omniprof/calibration/target_observations.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/dataset_reader.hpp"

namespace omniprof::cli {

struct TargetOptions {
  double threshold = -1;  // < 0: the sensor file's extraction.threshold
  std::vector<int> roi;
  std::string method = "polar";
  double min_length = EdgeSettings{}.min_length;
  int dilation = EdgeSettings{}.dilation;
};

inline void add_target_options(CLI::App* cmd, TargetOptions& o) {
  cmd->add_option("--threshold", o.threshold,
                  "Grey level above which a pixel is laser light (default: the sensor "
                  "file's extraction.threshold)")
      ->check(number_in(0.0, 65535.0));
  cmd->add_option("--roi", o.roi, "Region of interest u0 v0 u1 v1 (pixels) around the target")
      ->expected(4)
      ->check(number_in(0, 65536));
  cmd->add_option("--method", o.method,
                  "Segment-end method: polar (along the line's profile) or ellipse (the paper's)")
      ->check(CLI::IsMember({"polar", "ellipse"}))
      ->capture_default_str();
  cmd->add_option("--min-length", o.min_length, "Shortest segment used, pixels along the line")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_option("--dilation", o.dilation, "Dilation radius joining a broken line, pixels")
      ->check(number_in(0, 64))
      ->capture_default_str();
}

/// The checks one value cannot make: an --roi whose corners are inverted or equal is a usage
/// error, never the whole image. Called from the subcommand's callback, during parsing.
inline void check_target_options(const TargetOptions& o) {
  if (!o.roi.empty() && (o.roi[2] <= o.roi[0] || o.roi[3] <= o.roi[1])) {
    throw CLI::ValidationError(
        "--roi", fmt::format("{} {} {} {} is empty: give u0 v0 u1 v1 with u1 > u0 and v1 > v0", o.roi[0],
                             o.roi[1], o.roi[2], o.roi[3]));
  }
}

inline EdgeSettings edge_settings(const TargetOptions& o, const SensorConfig& sensor) {
  EdgeSettings s;
  s.threshold = o.threshold >= 0 ? o.threshold : sensor.extraction.threshold;
  s.method = o.method == "ellipse" ? EdgeMethod::RegionEllipse : EdgeMethod::PolarProfile;
  s.min_length = o.min_length;
  s.dilation = o.dilation;
  if (!o.roi.empty()) s.roi = {o.roi[0], o.roi[1], o.roi[2], o.roi[3]};
  return s;
}

/// The segments of a target `length` metres wide in every frame of `reader`. Throws
/// CalibrationError "no <name> line in any of the N frames (why): <advice>" when no
/// frame has one.
inline TargetObservations observe_segments(const DatasetReader& reader, const TargetOptions& o, double length,
                                           std::string_view name, std::string_view advice) {
  TargetEdgeFinder finder(reader.sensor(), edge_settings(o, reader.sensor()));
  TargetObservations obs = observe_target(reader, finder, length);
  if (obs.segments.empty()) {
    throw CalibrationError(fmt::format("no {} line in any of the {} frames ({}): {}", name, obs.frames,
                                       obs.rejected.empty() ? "no frames" : obs.rejected.front().reason,
                                       advice));
  }
  return obs;
}

}  // namespace omniprof::cli
