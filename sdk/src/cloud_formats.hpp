#pragma once
// Private: the format-specific writers behind open_cloud_writer(), and the
// fixed-size header trick they share.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "omniprof/atomic_file.hpp"
#include "omniprof/cloud_writer.hpp"

namespace omniprof::detail {

std::unique_ptr<CloudWriter> make_obj_writer(const std::filesystem::path& path);
std::unique_ptr<CloudWriter> make_ply_writer(const std::filesystem::path& path);
std::unique_ptr<CloudWriter> make_pcd_writer(const std::filesystem::path& path);

/// Pads `header` to exactly `size` bytes by lengthening the comment line that
/// starts with `comment` (which must end in '\n'), so that the point count can
/// be rewritten in place at the end without moving the data.
std::string pad_header(const std::string& header, const std::string& comment, std::size_t size);

/// Rewrites the header at the start of the file, then commits it.
void finish_with_header(AtomicFile& file, const std::string& header);

}  // namespace omniprof::detail
