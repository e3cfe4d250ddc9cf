// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// odometry.csv (docs/formats.md): header "timestamp_ns,x,y,z,qw,qx,qy,qz",
// T_world_base samples with strictly increasing timestamps.
#include <filesystem>
#include <span>
#include <vector>

#include "omniprof/core/pose.hpp"

namespace omniprof {

/// Throws IoError (unreadable) or FormatError naming the file and line for a
/// malformed row, a non-finite value, a non-unit quaternion (|q| off 1 by more
/// than 1e-4) or a timestamp that does not increase. Quaternions are normalised.
std::vector<PoseSample> read_odometry_csv(const std::filesystem::path& path);

/// Writes atomically; throws DomainError for non-increasing timestamps, IoError.
void write_odometry_csv(const std::filesystem::path& path, std::span<const PoseSample> samples);

}  // namespace omniprof
