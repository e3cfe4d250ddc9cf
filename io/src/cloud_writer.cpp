#include <algorithm>
#include <cctype>
#include <cstdio>

#include "cloud_formats.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/core/errors.hpp"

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

FixedHeaderWriter::FixedHeaderWriter(const std::filesystem::path& path, const CloudHeader& header)
    : file_(path), header_(header) {
  file_.write(padded_header());
}

void FixedHeaderWriter::commit() {
  if (std::fseek(file_.handle(), 0, SEEK_SET) != 0) {
    throw IoError("cannot write " + file_.target().string() + ": seek failed");
  }
  file_.write(padded_header());
  file_.commit();
}

std::string FixedHeaderWriter::padded_header() const {
  std::string text = header_.text(points_);
  const std::string comment = header_.comment;
  const auto at = text.find(comment);
  if (at == std::string::npos || text.size() > header_.size) throw Error("cloud header does not fit its reserved size");
  text.insert(at + comment.size() - 1, header_.size - text.size(), ' ');
  return text;
}

}  // namespace detail
}  // namespace omniprof
