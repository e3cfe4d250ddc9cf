// SPDX-License-Identifier: BSD-3-Clause
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>

#include "cloud_fields.hpp"
#include "cloud_formats.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/cloud_reader.hpp"

namespace omniprof {

CloudFormat cloud_format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj") return CloudFormat::Obj;
  if (ext == ".ply") return CloudFormat::Ply;
  if (ext == ".pcd") return CloudFormat::Pcd;
  if (ext == ".las") return CloudFormat::Las;
  if (ext == ".mcap") return CloudFormat::Mcap;
  throw ConfigError("output", "'" + path.string() +
                                  "': unknown point-cloud extension (use .obj, .ply, .pcd, .las or .mcap)");
}

CloudColor parse_cloud_color(const std::string& name) {
  if (name == "none") return CloudColor::None;
  if (name == "height") return CloudColor::Height;
  if (name == "intensity") return CloudColor::Intensity;
  if (name == "range_sigma") return CloudColor::RangeSigma;
  throw ConfigError("color", "'" + name + "': use none, height, intensity or range_sigma");
}

std::unique_ptr<CloudWriter> open_cloud_writer(const std::filesystem::path& path,
                                               const CloudWriterOptions& options) {
  switch (cloud_format_for(path)) {
    case CloudFormat::Obj:
      return detail::make_obj_writer(path);
    case CloudFormat::Ply:
      return detail::make_ply_writer(path, options);
    case CloudFormat::Pcd:
      return detail::make_pcd_writer(path, options);
    case CloudFormat::Las:
      return detail::make_las_writer(path, options);
    case CloudFormat::Mcap:
      return detail::make_mcap_writer(path, options);
  }
  return nullptr;
}

std::vector<CloudPoint> read_cloud(const std::filesystem::path& path, CloudFieldSet* fields) {
  switch (cloud_format_for(path)) {
    case CloudFormat::Obj:
      return read_obj(path, fields);
    case CloudFormat::Ply:
      return read_ply(path, fields);
    case CloudFormat::Pcd:
      return read_pcd(path, fields);
    case CloudFormat::Las:
    case CloudFormat::Mcap:
      break;
  }
  throw FormatError(path.string() +
                    ": OmniProf reads .obj, .ply and .pcd clouds; convert it (docs/formats.md)");
}

namespace detail {

FixedHeaderWriter::FixedHeaderWriter(const std::filesystem::path& path, std::size_t size, std::string comment)
    : file_(path), header_size_(size), comment_(std::move(comment)) {
  file_.write(std::string(size, ' '));
}

void FixedHeaderWriter::commit() {
  finish();
  const std::string text = padded_header();
  if (std::fseek(file_.handle(), 0, SEEK_SET) != 0) {
    throw IoError("cannot write " + file_.target().string() + ": seek failed");
  }
  file_.write(text);
  file_.commit();
}

void FixedHeaderWriter::write_packed(std::span<const CloudPoint> points, std::size_t extra) {
  constexpr std::size_t kChunk = 8192;
  const std::size_t record = kPackedPointSize + extra;
  for (std::size_t start = 0; start < points.size(); start += kChunk) {
    const auto chunk = points.subspan(start, std::min(kChunk, points.size() - start));
    buffer_.assign(chunk.size() * record, 0);  // capacity kept: no allocation in steady state
    if (extra == 0) {
      pack_points(chunk, buffer_.data());
    } else {
      for (std::size_t i = 0; i < chunk.size(); ++i)
        pack_points(chunk.subspan(i, 1), buffer_.data() + i * record);
    }
    file_.write(buffer_.data(), buffer_.size());
  }
  points_ += points.size();
}

std::string FixedHeaderWriter::padded_header() const {
  std::string text = header();
  if (text.size() == header_size_) return text;
  const auto at = comment_.empty() ? std::string::npos : text.find(comment_);
  if (at == std::string::npos || text.size() > header_size_)
    throw Error("cloud header does not fit its reserved size");
  text.insert(at + comment_.size() - 1, header_size_ - text.size(), ' ');
  return text;
}

}  // namespace detail
}  // namespace omniprof
