// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/csv_odometry_source.hpp"

#include <algorithm>

#include "omniprof/io/odometry.hpp"

namespace omniprof {
namespace {

OdometryConfig sized_for(OdometryConfig config, std::size_t samples) {
  config.clock_mode = ClockMode::Host;
  config.buffer.capacity = std::max({config.buffer.capacity, samples, std::size_t{2}});
  return config;
}

}  // namespace

CsvOdometrySource::CsvOdometrySource(std::filesystem::path path, OdometryConfig config)
    : CsvOdometrySource(path, config, read_odometry_csv(path)) {}

CsvOdometrySource::CsvOdometrySource(std::filesystem::path path, const OdometryConfig& config,
                                     std::vector<PoseSample> samples)
    : OdometrySource(sized_for(config, samples.size())), path_(std::move(path)) {
  for (const PoseSample& s : samples) ingest_recorded(s);
  set_connected(true);
}

std::string CsvOdometrySource::describe() const { return "csv:" + path_.string(); }

}  // namespace omniprof
