// SPDX-License-Identifier: BSD-3-Clause
// PLY: binary little-endian, the fields of cloud_fields.hpp as the vertex element,
// optionally coloured. The reader takes ASCII and binary PLY as PCL and Open3D write them.
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>

#include "cloud_fields.hpp"
#include "cloud_formats.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/color_map.hpp"

namespace omniprof {
namespace {

using detail::ScalarType;

constexpr const char* kComment = "comment written by OmniProf\n";

const char* ply_type_name(ScalarType t) {
  switch (t) {
    case ScalarType::I32:
      return "int";
    case ScalarType::F32:
      return "float";
    case ScalarType::F64:
      return "double";
    default:
      return "uchar";
  }
}

std::optional<ScalarType> ply_type(const std::string& t) {
  if (t == "char" || t == "int8") return ScalarType::I8;
  if (t == "uchar" || t == "uint8") return ScalarType::U8;
  if (t == "short" || t == "int16") return ScalarType::I16;
  if (t == "ushort" || t == "uint16") return ScalarType::U16;
  if (t == "int" || t == "int32") return ScalarType::I32;
  if (t == "uint" || t == "uint32") return ScalarType::U32;
  if (t == "float" || t == "float32") return ScalarType::F32;
  if (t == "double" || t == "float64") return ScalarType::F64;
  return std::nullopt;
}

class PlyWriter final : public detail::FixedHeaderWriter {
 public:
  PlyWriter(const std::filesystem::path& path, CloudColor color)
      : FixedHeaderWriter(path, 512, kComment), color_(color) {}

  void write(std::span<const CloudPoint> points) override {
    if (color_ != CloudColor::None) {
      for (const CloudPoint& p : points) {
        const float v = colored_value(p);
        low_ = std::min(low_, v);
        high_ = std::max(high_, v);
      }
    }
    write_packed(points, color_ == CloudColor::None ? 0 : 3);
  }

 private:
  float colored_value(const CloudPoint& p) const {
    return color_ == CloudColor::Height ? p.z : color_ == CloudColor::Intensity ? p.intensity : p.range_sigma;
  }

  std::string header() const override {
    std::string text = fmt::format(
        "ply\nformat binary_little_endian 1.0\n{}"
        "comment world frame, metres; range_sigma: predicted 1-sigma range error, m; time: frame timestamp, "
        "s\n"
        "element vertex {}\n",
        kComment, points_);
    for (const auto& f : detail::written_fields())
      text += fmt::format("property {} {}\n", ply_type_name(f.type), f.name);
    if (color_ != CloudColor::None) text += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    return text + "end_header\n";
  }

  // The colour scale is the cloud's own range, known only now: one pass over the
  // records written, in bounded chunks, fills in their colour bytes.
  void finish() override {
    if (color_ == CloudColor::None || points_ == 0) return;
    constexpr std::size_t kRecord = detail::kPackedPointSize + 3;
    constexpr std::size_t kChunk = 8192;
    std::vector<std::uint8_t> chunk(kChunk * kRecord);
    const float span = high_ > low_ ? high_ - low_ : 1.0f;
    const auto& field = detail::written_fields()[color_ == CloudColor::Height      ? 2
                                                 : color_ == CloudColor::Intensity ? 3
                                                                                   : 6];
    std::FILE* f = file_.handle();
    for (std::uint64_t start = 0; start < points_; start += kChunk) {
      const std::size_t n = std::min<std::uint64_t>(kChunk, points_ - start);
      const auto at = static_cast<long>(header_size_ + start * kRecord);
      if (std::fseek(f, at, SEEK_SET) != 0 || std::fread(chunk.data(), kRecord, n, f) != n) {
        throw IoError("cannot colour " + file_.target().string() + ": read-back failed");
      }
      for (std::size_t i = 0; i < n; ++i) {
        std::uint8_t* rec = chunk.data() + i * kRecord;
        const double v = detail::read_scalar(rec + field.offset, field.type, false);
        const Rgb c = color_at(ColorMap::Viridis, (v - low_) / span);
        rec[detail::kPackedPointSize] = c.r;
        rec[detail::kPackedPointSize + 1] = c.g;
        rec[detail::kPackedPointSize + 2] = c.b;
      }
      if (std::fseek(f, at, SEEK_SET) != 0) throw IoError("cannot colour " + file_.target().string());
      file_.write(chunk.data(), n * kRecord);
    }
  }

  CloudColor color_;
  float low_ = std::numeric_limits<float>::infinity();
  float high_ = -std::numeric_limits<float>::infinity();
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<detail::CloudField> properties;
  std::size_t stride = 0;
  bool has_list = false;
};

enum class PlyEncoding { Ascii, Little, Big };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::Ascii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // offset of the data
};

PlyHeader parse_ply_header(const std::string& data, const std::string& file) {
  const auto fail = [&](const std::string& what) { return FormatError(file + ": " + what); };
  if (data.rfind("ply", 0) != 0) throw fail("not a PLY file (no 'ply' magic)");
  PlyHeader h;
  std::size_t pos = 0;
  bool format_seen = false;
  for (int line_no = 1;; ++line_no) {
    const auto eol = data.find('\n', pos);
    if (std::min(eol, data.size()) - pos > detail::kMaxHeaderLine)
      throw fail(fmt::format("header line {} is longer than {} bytes", line_no, detail::kMaxHeaderLine));
    if (eol == std::string::npos) throw fail("header has no end_header line");
    std::string line = data.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header") break;
    if (word == "format") {
      std::string kind;
      words >> kind;
      if (kind == "ascii")
        h.encoding = PlyEncoding::Ascii;
      else if (kind == "binary_little_endian")
        h.encoding = PlyEncoding::Little;
      else if (kind == "binary_big_endian")
        h.encoding = PlyEncoding::Big;
      else
        throw fail(fmt::format("line {}: unknown format '{}'", line_no, kind));
      format_seen = true;
    } else if (word == "element") {
      PlyElement e;
      std::string count;
      if (!(words >> e.name >> count))
        throw fail(fmt::format("line {}: bad element line '{}'", line_no, line));
      e.count = detail::header_count(count, data.size(), file, "element " + e.name);
      h.elements.push_back(e);
    } else if (word == "property") {
      if (h.elements.empty()) throw fail(fmt::format("line {}: property before any element", line_no));
      PlyElement& e = h.elements.back();
      std::string type, name;
      words >> type >> name;
      if (type == "list") {
        e.has_list = true;
        continue;
      }
      const auto t = ply_type(type);
      if (!t || name.empty()) throw fail(fmt::format("line {}: unsupported property '{}'", line_no, line));
      e.properties.push_back({name, *t, e.stride});
      e.stride += detail::scalar_size(*t);
    }
  }
  if (!format_seen) throw fail("header has no format line");
  h.body = pos;
  return h;
}

// Splits the ASCII body into lines, handing each line's numbers to `row`.
template <typename Row>
void for_ascii_rows(const std::string& data, std::size_t& pos, std::uint64_t rows, const std::string& file,
                    Row&& row) {
  std::vector<double> values;
  for (std::uint64_t r = 0; r < rows; ++r) {
    if (pos >= data.size())
      throw FormatError(fmt::format("{}: truncated: {} rows expected, {} found", file, rows, r));
    auto eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    const char* p = data.data() + pos;
    const char* end = data.data() + eol;
    pos = eol + 1;
    values.clear();
    while (true) {
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      if (p == end) break;
      double v = 0;
      const auto [next, ec] = std::from_chars(p, end, v);
      if (ec != std::errc()) throw FormatError(fmt::format("{}: data row {}: not a number", file, r + 1));
      values.push_back(v);
      p = next;
    }
    row(values, r);
  }
}

}  // namespace

std::unique_ptr<CloudWriter> detail::make_ply_writer(const std::filesystem::path& path,
                                                     const CloudWriterOptions& options) {
  return std::make_unique<PlyWriter>(path, options.color);
}

std::vector<CloudPoint> read_ply(const std::filesystem::path& path, CloudFieldSet* fields) {
  const std::string file = path.string();
  const std::string data = read_text_file(path);
  const PlyHeader h = parse_ply_header(data, file);
  const auto vertex =
      std::find_if(h.elements.begin(), h.elements.end(), [](const auto& e) { return e.name == "vertex"; });
  if (vertex == h.elements.end()) throw FormatError(file + ": no vertex element");
  if (vertex->has_list) throw FormatError(file + ": list properties in the vertex element are not supported");
  const detail::PointLayout layout(vertex->properties, file, "vertex");
  if (fields != nullptr) *fields = layout.field_set();
  std::vector<CloudPoint> points;
  std::size_t pos = h.body;
  if (h.encoding == PlyEncoding::Ascii) {
    for (auto e = h.elements.begin(); e != vertex; ++e)
      for_ascii_rows(data, pos, e->count, file, [](auto&, auto) {});
    points.reserve(std::min<std::uint64_t>(vertex->count, data.size() / 2));
    for_ascii_rows(data, pos, vertex->count, file, [&](const std::vector<double>& v, std::uint64_t r) {
      if (v.size() != vertex->properties.size()) {
        throw FormatError(fmt::format("{}: vertex {}: {} values for {} properties", file, r, v.size(),
                                      vertex->properties.size()));
      }
      const CloudPoint p = layout.decode(v, r);
      if (detail::finite_xyz(p)) points.push_back(p);
    });
    return points;
  }
  for (auto e = h.elements.begin(); e != vertex; ++e) {
    if (e->has_list) throw FormatError(file + ": an element with list properties precedes the vertices");
    if (e->stride > 0 && e->count > (data.size() - std::min(pos, data.size())) / e->stride) {
      throw FormatError(fmt::format("{}: truncated: element '{}' runs past the end", file, e->name));
    }
    pos += e->count * e->stride;
  }
  const std::size_t have = data.size() > pos ? data.size() - pos : 0;
  if (vertex->stride == 0 || have / vertex->stride < vertex->count) {
    throw FormatError(fmt::format("{}: truncated: {} vertices of {} bytes need {} bytes, the file holds {}",
                                  file, vertex->count, vertex->stride, vertex->count * vertex->stride, have));
  }
  points.reserve(vertex->count);
  const auto* base = reinterpret_cast<const std::uint8_t*>(data.data()) + pos;
  const bool swap = h.encoding == PlyEncoding::Big;
  for (std::uint64_t i = 0; i < vertex->count; ++i) {
    const CloudPoint p = layout.decode(base + i * vertex->stride, swap, i);
    if (detail::finite_xyz(p)) points.push_back(p);
  }
  return points;
}

}  // namespace omniprof
