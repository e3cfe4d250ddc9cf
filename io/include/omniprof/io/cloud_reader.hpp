// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Point-cloud readers for the files the writers produce (tests, error evaluation).
#include <filesystem>
#include <vector>

#include "omniprof/core/cloud_point.hpp"

namespace omniprof {

/// Binary little-endian PLY with float x, y, z and optionally intensity, ray,
/// frame, range_sigma (any scalar PLY type). Throws FormatError naming the file.
std::vector<CloudPoint> read_ply(const std::filesystem::path& path);
/// `v x y z` lines (other lines ignored); a malformed `v` line is a FormatError naming file and line.
std::vector<CloudPoint> read_obj(const std::filesystem::path& path);
/// Binary PCD with float fields x y z (and intensity).
std::vector<CloudPoint> read_pcd(const std::filesystem::path& path);
/// By extension, like open_cloud_writer().
std::vector<CloudPoint> read_cloud(const std::filesystem::path& path);

}  // namespace omniprof
