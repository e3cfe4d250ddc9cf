#pragma once
// Private: the format-specific writers behind open_cloud_writer(), and the
// fixed-size header trick they share.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_writer.hpp"

namespace omniprof::detail {

std::unique_ptr<CloudWriter> make_obj_writer(const std::filesystem::path& path);
std::unique_ptr<CloudWriter> make_ply_writer(const std::filesystem::path& path);
std::unique_ptr<CloudWriter> make_pcd_writer(const std::filesystem::path& path);

/// The layout of a binary format's header, which carries the point count.
struct CloudHeader {
  std::size_t size = 0;        ///< bytes reserved for it at the start of the file
  const char* comment = "";    ///< its comment line (ending in '\n'), lengthened to fill `size`
  std::string (*text)(std::uint64_t points) = nullptr;  ///< the header for a point count, unpadded
};

/// A binary cloud writer: the header is written with a count of 0 first and rewritten
/// in place with the real count on commit(), so the points never move.
class FixedHeaderWriter : public CloudWriter {
 public:
  FixedHeaderWriter(const std::filesystem::path& path, const CloudHeader& header);
  void commit() final;

 protected:
  AtomicFile file_;

 private:
  std::string padded_header() const;
  CloudHeader header_;
};

}  // namespace omniprof::detail
