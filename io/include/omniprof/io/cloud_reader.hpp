// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Point-cloud readers for the files the writers produce (tests, error evaluation).
#include <filesystem>
#include <vector>

#include "omniprof/core/cloud_point.hpp"

namespace omniprof {

/// The fields a cloud file holds besides x, y and z; the readers give an absent one as 0,
/// so what a file does not hold (an OBJ's frames) must not be judged from the points.
struct CloudFieldSet {
  bool intensity = false;
  bool ray = false;
  bool frame = false;
  bool range_sigma = false;
  bool time = false;
};

/// Binary little-endian PLY with float x, y, z and optionally intensity, ray,
/// frame, range_sigma (any scalar PLY type). Throws FormatError naming the file.
std::vector<CloudPoint> read_ply(const std::filesystem::path& path, CloudFieldSet* fields = nullptr);
/// `v x y z` lines (other lines ignored); a malformed `v` line is a FormatError naming file and line.
std::vector<CloudPoint> read_obj(const std::filesystem::path& path, CloudFieldSet* fields = nullptr);
/// Binary PCD with float fields x y z (and intensity).
std::vector<CloudPoint> read_pcd(const std::filesystem::path& path, CloudFieldSet* fields = nullptr);
/// By extension, like open_cloud_writer(). `fields`, when given, receives what the file holds.
std::vector<CloudPoint> read_cloud(const std::filesystem::path& path, CloudFieldSet* fields = nullptr);

}  // namespace omniprof
