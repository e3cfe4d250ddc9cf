// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// odometry.csv (docs/formats.md) behind the live interface: every sample is
// there from the start, stamped in this host's clock (ClockMode::Host), for
// replays and rehearsals without a robot.
#include <filesystem>
#include <vector>

#include "omniprof/odometry/odometry_source.hpp"

namespace omniprof {

class CsvOdometrySource final : public OdometrySource {
 public:
  /// Throws IoError/FormatError from read_odometry_csv(). The buffer grows to
  /// hold the whole file.
  explicit CsvOdometrySource(std::filesystem::path path, OdometryConfig config = {});
  std::string describe() const override;

 private:
  CsvOdometrySource(std::filesystem::path path, const OdometryConfig& config,
                    std::vector<PoseSample> samples);

  std::filesystem::path path_;
};

}  // namespace omniprof
