#include <algorithm>
#include <cctype>

#include "cloud_formats.hpp"
#include "omniprof/cloud_reader.hpp"
#include "omniprof/errors.hpp"

namespace omniprof {

CloudFormat cloud_format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj") return CloudFormat::Obj;
  if (ext == ".ply") return CloudFormat::Ply;
  if (ext == ".pcd") return CloudFormat::Pcd;
  throw ConfigError("output", "'" + path.string() + "': unknown point-cloud extension (use .obj, .ply or .pcd)");
}

std::unique_ptr<CloudWriter> open_cloud_writer(const std::filesystem::path& path) {
  switch (cloud_format_for(path)) {
    case CloudFormat::Obj: return detail::make_obj_writer(path);
    case CloudFormat::Ply: return detail::make_ply_writer(path);
    case CloudFormat::Pcd: return detail::make_pcd_writer(path);
  }
  return nullptr;
}

std::vector<CloudPoint> read_cloud(const std::filesystem::path& path) {
  switch (cloud_format_for(path)) {
    case CloudFormat::Obj: return read_obj(path);
    case CloudFormat::Ply: return read_ply(path);
    case CloudFormat::Pcd: return read_pcd(path);
  }
  return {};
}

namespace detail {

std::string pad_header(const std::string& header, const std::string& comment, std::size_t size) {
  const auto at = header.find(comment);
  if (at == std::string::npos || header.size() > size) throw Error("cloud header does not fit its reserved size");
  std::string padded = header;
  padded.insert(at + comment.size() - 1, size - header.size(), ' ');
  return padded;
}

void finish_with_header(AtomicFile& file, const std::string& header) {
  if (std::fseek(file.handle(), 0, SEEK_SET) != 0) {
    throw IoError("cannot write " + file.target().string() + ": seek failed");
  }
  file.write(header);
  file.commit();
}

}  // namespace detail
}  // namespace omniprof
