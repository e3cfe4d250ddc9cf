#pragma once
// Options shared by the commands that find target segments (calibrate params, measure board).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "omniprof/calibration/target_edges.hpp"
#include "omniprof/errors.hpp"

namespace omniprof::cli {

struct TargetOptions {
  double threshold = -1;  // < 0: the sensor file's extraction.threshold
  std::vector<int> roi;
  std::string method = "polar";
  double min_length = EdgeSettings{}.min_length;
  int dilation = EdgeSettings{}.dilation;
};

inline void add_target_options(CLI::App* cmd, TargetOptions& o) {
  cmd->add_option("--threshold", o.threshold, "Grey level above which a pixel is laser light (default: the sensor "
                                              "file's extraction.threshold)");
  cmd->add_option("--roi", o.roi, "Region of interest u0 v0 u1 v1 (pixels) around the target")->expected(4);
  cmd->add_option("--method", o.method, "Segment-end method: polar (along the line's profile) or ellipse (the paper's)")
      ->check(CLI::IsMember({"polar", "ellipse"}))
      ->capture_default_str();
  cmd->add_option("--min-length", o.min_length, "Shortest segment used, pixels along the line")->capture_default_str();
  cmd->add_option("--dilation", o.dilation, "Dilation radius joining a broken line, pixels")->capture_default_str();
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

}  // namespace omniprof::cli
