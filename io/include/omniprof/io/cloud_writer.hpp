// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Streaming point-cloud writers (docs/formats.md): constant memory, written
// under a temporary name and renamed onto the requested one by commit().
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "omniprof/core/cloud_point.hpp"

namespace omniprof {

enum class CloudFormat : unsigned char { Obj, Ply, Pcd, Las, Mcap };

/// By extension (.obj, .ply, .pcd, .las, .mcap, any case); throws ConfigError (key "output") otherwise.
CloudFormat cloud_format_for(const std::filesystem::path& path);

/// What the optional PLY colour shows (normalised to the cloud's own range).
enum class CloudColor : unsigned char { None, Height, Intensity, RangeSigma };

/// Parses "none", "height", "intensity", "range_sigma"; throws ConfigError (key "color").
CloudColor parse_cloud_color(const std::string& name);

struct CloudWriterOptions {
  CloudColor color = CloudColor::None;  ///< PLY: adds uchar red, green, blue
  bool organized = false;               ///< PCD: width = rays, height = frames, NaN where no peak
  int rays = 2048;                      ///< rays a frame (organised PCD)
  std::string crs;                      ///< LAS: "EPSG:25832" for the WKT record; empty: none
  /// T_base_sensor (the mount): MCAP publishes it on /tf_static.
  Eigen::Isometry3d base_sensor = Eigen::Isometry3d::Identity();
};

/// One frame's context, given before its points by writers of per-frame formats.
struct CloudFrame {
  std::uint64_t index = 0;
  std::int64_t timestamp_ns = 0;
  Eigen::Isometry3d world_base = Eigen::Isometry3d::Identity();  ///< T_world_base at the frame's time
};

class CloudWriter {
 public:
  /// Without commit() (an error, an exception) nothing is left under the requested name.
  virtual ~CloudWriter() = default;
  /// Starts a frame: the points written next belong to it. Formats that group points
  /// by frame (organised PCD, MCAP) need it; the others ignore it.
  virtual void begin_frame(const CloudFrame& /*frame*/) {}
  /// Appends points; throws IoError (disk full...).
  virtual void write(std::span<const CloudPoint> points) = 0;
  /// Completes the file and renames it into place; throws IoError.
  virtual void commit() = 0;
  std::uint64_t points() const { return points_; }

 protected:
  std::uint64_t points_ = 0;
};

/// Opens a writer for `path` in the format its extension names. Throws ConfigError
/// for an unknown extension or bad options, IoError when the folder is not writable.
std::unique_ptr<CloudWriter> open_cloud_writer(const std::filesystem::path& path,
                                               const CloudWriterOptions& options = {});

}  // namespace omniprof
