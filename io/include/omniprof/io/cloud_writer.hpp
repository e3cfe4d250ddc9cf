#pragma once
// Streaming point-cloud writers (docs/formats.md): constant memory, written
// under a temporary name and renamed onto the requested one by commit().
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>

#include "omniprof/core/cloud_point.hpp"

namespace omniprof {

enum class CloudFormat : unsigned char { Obj, Ply, Pcd };

/// By extension (.obj, .ply, .pcd, any case); throws ConfigError (key "output") otherwise.
CloudFormat cloud_format_for(const std::filesystem::path& path);

class CloudWriter {
 public:
  /// Without commit() (an error, an exception) nothing is left under the requested name.
  virtual ~CloudWriter() = default;
  /// Appends points; throws IoError (disk full...).
  virtual void write(std::span<const CloudPoint> points) = 0;
  /// Completes the file and renames it into place; throws IoError.
  virtual void commit() = 0;
  std::uint64_t points() const { return points_; }

 protected:
  std::uint64_t points_ = 0;
};

/// Opens a writer for `path` in the format its extension names. Throws ConfigError
/// for an unknown extension, IoError when the folder is not writable.
std::unique_ptr<CloudWriter> open_cloud_writer(const std::filesystem::path& path);

}  // namespace omniprof
