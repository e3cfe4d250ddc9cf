// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Private: the format-specific writers behind open_cloud_writer(), and the
// fixed-size header trick they share.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_writer.hpp"

namespace omniprof::detail {

std::unique_ptr<CloudWriter> make_obj_writer(const std::filesystem::path& path);
std::unique_ptr<CloudWriter> make_ply_writer(const std::filesystem::path& path,
                                             const CloudWriterOptions& options);
std::unique_ptr<CloudWriter> make_pcd_writer(const std::filesystem::path& path,
                                             const CloudWriterOptions& options);
std::unique_ptr<CloudWriter> make_las_writer(const std::filesystem::path& path,
                                             const CloudWriterOptions& options);
std::unique_ptr<CloudWriter> make_mcap_writer(const std::filesystem::path& path,
                                              const CloudWriterOptions& options);

/// A binary cloud writer whose header carries counts known only at the end: `size`
/// bytes are reserved first and the header is written over them on commit(), so the
/// points never move.
class FixedHeaderWriter : public CloudWriter {
 public:
  /// A text header is padded to `size` with spaces inserted before the end of its
  /// line `comment` (which ends in '\n'); a binary one (`comment` empty) must fit exactly.
  FixedHeaderWriter(const std::filesystem::path& path, std::size_t size, std::string comment);
  void commit() final;

 protected:
  /// Last writes before the header (a pending row, a pass over the points).
  virtual void finish() {}
  /// The header for what has been written.
  virtual std::string header() const = 0;
  /// Packs and writes points in bounded chunks, `extra` zero bytes after each record.
  void write_packed(std::span<const CloudPoint> points, std::size_t extra = 0);

  AtomicFile file_;
  std::size_t header_size_;

 private:
  std::string padded_header() const;
  std::string comment_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace omniprof::detail
