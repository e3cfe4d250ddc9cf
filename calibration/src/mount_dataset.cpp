// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/mount_dataset.hpp"

#include <nlohmann/json.hpp>
#include <numbers>

#include "omniprof/calibration/refined_process.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/process.hpp"

namespace omniprof {

MountDatasetResult calibrate_mount_dataset(const MountDatasetOptions& options) {
  if (options.point_stride < 1) throw ConfigError("point_stride", "must be >= 1");
  MountCalibrationOptions calibration = options.calibration;
  if (calibration.stop == nullptr) calibration.stop = options.stop;
  const MountCalibrator calibrator(calibration);  // bad options fail before any work
  DatasetReaderOptions ropts;
  ropts.sensor = options.sensor;
  const DatasetReader reader(options.dataset, ropts);
  ProcessOptions process;
  process.threads = options.threads;
  process.stop = options.stop;
  process.frames = options.frames;
  std::vector<ScanProfile> profiles;
  // The pipeline's extraction and odometry, no cloud: the frames are taken before writing.
  process.refine = [&](std::vector<SensorFrameCloud>& frames, const SensorConfig&) {
    profiles = scan_profiles(frames, options.point_stride);
    frames.clear();
  };
  process_frames(reader, process, {});
  MountDatasetResult result;
  result.frames = profiles.size();
  if (options.calibrating) options.calibrating(profiles.size());
  result.calibration = calibrator.calibrate(profiles, reader.sensor().mount);
  result.sensor = reader.sensor();
  result.sensor.mount = result.calibration.base_sensor;
  return result;
}

std::string mount_calibration_json(const MountCalibration& c) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const auto units = [&](int k) { return k < 3 ? kDeg : 1.0; };  // degrees, metres
  nlohmann::json parameters = nlohmann::json::object();
  for (int k = 0; k < 6; ++k) {
    const double u = units(k);
    parameters[kMountParameters[static_cast<std::size_t>(k)]] = {
        {"correction", c.correction(k) * u},
        {"sigma",
         c.determined[static_cast<std::size_t>(k)] ? nlohmann::json(c.sigma(k) * u) : nlohmann::json()},
        {"determined", c.determined[static_cast<std::size_t>(k)]}};
  }
  nlohmann::json covariance = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < 6; ++j) row.push_back(c.covariance(i, j) * units(i) * units(j));
    covariance.push_back(row);
  }
  const auto mount = [](const Eigen::Isometry3d& m) {
    const Eigen::Quaterniond q(m.linear());
    const Eigen::Vector3d& t = m.translation();
    return nlohmann::json{{"translation", {t.x(), t.y(), t.z()}}, {"rotation", {q.w(), q.x(), q.y(), q.z()}}};
  };
  const nlohmann::json doc{{"mount", mount(c.base_sensor)},
                           {"start", mount(c.start)},
                           {"parameters", parameters},
                           {"covariance", covariance},
                           {"held", c.held},
                           {"residuals", c.residuals},
                           {"rms_before", c.rms_before},
                           {"rms_after", c.rms_after},
                           {"residual_sigma", c.residual_sigma},
                           {"rounds", c.rounds},
                           {"seconds", c.seconds}};
  return doc.dump();
}

}  // namespace omniprof
