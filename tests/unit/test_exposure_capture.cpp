// SPDX-License-Identifier: BSD-3-Clause
// Exposure control over a whole capture of the virtual sensor: a drive through a pipe from
// a white stretch into a black one and back (auto against off), and white and black targets
// side by side (multiple).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <vector>

#include "omniprof/acquisition/capture_session.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/sim/sim_source.hpp"

namespace omniprof {
namespace {

namespace fs = std::filesystem;

struct FrameLine {
  double peak_share = 0;
  double saturated_share = 0;
  double exposure_us = 0;
};

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("omniprof_exposure_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

/// The pipe, every in-fan ray on the wall, with reflectivity along the drive: white for the
/// first 40 frames, black for the next 40, white again.
SimulationConfig white_black_white() {
  SimulationConfig c = default_simulation_config("pipe");
  c.frames = 120;
  // A dark pipe: the extractor's threshold is absolute, so the ambient light, which grows
  // with exposure too, must stay below it at the black stretch's long exposure.
  c.render.ambient = 1.0;
  const double x0 = VirtualSensor(c).sensor_pose(0).translation().x();
  const double spacing = c.drive.frame_spacing;
  c.exposure.stretches = {{x0 - 1, x0 + 40 * spacing, 2.5},
                          {x0 + 40 * spacing, x0 + 80 * spacing, 0.1},
                          {x0 + 80 * spacing, x0 + 10, 2.5}};
  return c;
}

std::vector<FrameLine> capture(const SimulationConfig& config, ExposureControlConfig exposure,
                               double start_us, const std::string& name) {
  SimSourceOptions so;
  so.exposure = {start_us, 0};
  SimSource source(config, so);
  CaptureOptions o;
  o.output = scratch(name);
  o.exposure = exposure;
  std::vector<FrameLine> lines;
  o.profile_ready = [&lines](const FrameView&, const Profile& p, const std::optional<Eigen::Isometry3d>&) {
    lines.push_back({static_cast<double>(p.rays_with_peak) / p.rays_in_fan,
                     static_cast<double>(p.saturated) / std::max(1, p.rays_with_peak), p.frame.exposure_us});
  };
  const CaptureStats s = run_capture(source, o);
  EXPECT_TRUE(s.error.empty()) << s.error;
  // What each frame was taken with is in the recording.
  DatasetReader reader(o.output);
  const std::size_t per_profile =
      exposure.mode == ExposureMode::Multiple ? exposure_cycle(exposure, {}).size() : 1;
  EXPECT_EQ(reader.size(), lines.size() * per_profile);
  if (reader.size() == lines.size() && exposure.mode == ExposureMode::Auto) {
    for (std::size_t k = 0; k < reader.size(); ++k)
      EXPECT_DOUBLE_EQ(reader.info(k).exposure_us, lines[k].exposure_us);
  }
  fs::remove_all(o.output);
  return lines;
}

/// Frames from 10 after each change of stretch up to the next that miss the numbers.
int frames_missing(const std::vector<FrameLine>& lines) {
  int missing = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (k % 40 < 10) continue;
    missing += lines[k].peak_share < 0.99 || lines[k].saturated_share > 0.01;
  }
  return missing;
}

TEST(ExposureCapture, AutoHoldsTheLineFromWhiteIntoBlackAndBack) {
  const SimulationConfig config = white_black_white();
  ExposureControlConfig autox;
  autox.mode = ExposureMode::Auto;
  const double start = 433;  // right for the white stretch
  const auto with_auto = capture(config, autox, start, "auto");
  const auto with_off = capture(config, ExposureControlConfig{}, start, "off");
  ASSERT_EQ(with_auto.size(), 120u);
  ASSERT_EQ(with_off.size(), 120u);
  if (std::getenv("OMNIPROF_EXPOSURE_TRACE") != nullptr) {
    for (std::size_t k = 0; k < with_auto.size(); ++k) {
      std::cout << k << " " << with_auto[k].exposure_us << " " << with_auto[k].peak_share << " "
                << with_auto[k].saturated_share << "\n";
    }
  }
  const int auto_missing = frames_missing(with_auto);
  const int off_missing = frames_missing(with_off);
  std::cout << "frames missing >= 99 % peaks / <= 1 % saturated, 10 frames after each change: auto "
            << auto_missing << " of 90, off " << off_missing << " of 90\n";
  EXPECT_EQ(auto_missing, 0);
  EXPECT_GE(off_missing, 25);  // the whole black stretch
  // Black needs more light: auto lengthened the exposure there, and shortened it again after.
  EXPECT_GT(with_auto[75].exposure_us, 5 * with_auto[35].exposure_us);
  EXPECT_LT(with_auto[115].exposure_us, 2 * with_auto[35].exposure_us);
}

TEST(ExposureCapture, MultipleMergesWhiteAndBlackTargetsSideBySide) {
  SimulationConfig config = default_simulation_config("pipe");
  config.frames = 12;
  config.exposure.sectors = {{-90, 90, 2.5}, {90, 270, 0.1}};  // white right of the fan, black left
  ExposureControlConfig multiple;
  multiple.mode = ExposureMode::Multiple;
  multiple.min_us = 300;
  multiple.max_us = 6000;
  multiple.cycle_length = 3;
  const auto merged = capture(config, multiple, 0, "multiple");
  ASSERT_EQ(merged.size(), 4u);  // one merged profile a cycle of three frames
  for (const FrameLine& line : merged) {
    EXPECT_GE(line.peak_share, 0.99);
    EXPECT_LE(line.saturated_share, 0.0);
  }
  // Either exposure alone loses one of the targets.
  ExposureControlConfig off;
  for (const double e : {300.0, 6000.0}) {
    const auto single = capture(config, off, e, "single");
    EXPECT_TRUE(single[0].peak_share < 0.99 || single[0].saturated_share > 0.01) << e;
  }
}

}  // namespace
}  // namespace omniprof
