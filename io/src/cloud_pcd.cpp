// SPDX-License-Identifier: BSD-3-Clause
// PCD v0.7: binary, every field of cloud_fields.hpp, optionally organised (one row a
// frame). The reader takes ASCII and binary PCD with any scalar fields (PCL, Open3D).
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <vector>

#include "cloud_fields.hpp"
#include "cloud_formats.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/cloud_reader.hpp"

namespace omniprof {
namespace {

using detail::ScalarType;

constexpr const char* kComment = "# .PCD v0.7 - written by OmniProf\n";

char pcd_type_letter(ScalarType t) {
  return t == ScalarType::F32 || t == ScalarType::F64 ? 'F' : (t == ScalarType::U8 ? 'U' : 'I');
}

std::optional<ScalarType> pcd_type(char letter, int size) {
  const bool f = letter == 'F', i = letter == 'I', u = letter == 'U';
  if (f && size == 4) return ScalarType::F32;
  if (f && size == 8) return ScalarType::F64;
  if (size == 1 && (i || u)) return i ? ScalarType::I8 : ScalarType::U8;
  if (size == 2 && (i || u)) return i ? ScalarType::I16 : ScalarType::U16;
  if (size == 4 && (i || u)) return i ? ScalarType::I32 : ScalarType::U32;
  if (size == 8 && (i || u)) return i ? ScalarType::I64 : ScalarType::U64;
  return std::nullopt;
}

class PcdWriter final : public detail::FixedHeaderWriter {
 public:
  PcdWriter(const std::filesystem::path& path, const CloudWriterOptions& o)
      : FixedHeaderWriter(path, 320, kComment), organized_(o.organized), rays_(o.rays) {
    if (organized_ && rays_ <= 0) throw ConfigError("rays", "an organised PCD needs rays > 0");
    if (organized_) {
      row_.resize(static_cast<std::size_t>(rays_) * detail::kPackedPointSize);
      clear_row();
    }
  }

  void begin_frame(const CloudFrame& /*frame*/) override {
    if (organized_) flush_row();
    in_row_ = organized_;
  }

  void write(std::span<const CloudPoint> points) override {
    if (!organized_) {
      write_packed(points);
      return;
    }
    if (!in_row_) throw Error("organised PCD: points written outside a frame (begin_frame)");
    for (const CloudPoint& p : points) {
      if (p.ray < 0 || p.ray >= rays_)
        throw Error(fmt::format("organised PCD: ray {} outside 0..{}", p.ray, rays_ - 1));
      detail::pack_points(std::span(&p, 1),
                          row_.data() + static_cast<std::size_t>(p.ray) * detail::kPackedPointSize);
    }
    points_ += points.size();
  }

 private:
  void flush_row() {
    if (!in_row_) return;
    file_.write(row_.data(), row_.size());
    ++rows_;
    clear_row();
  }
  void clear_row() {
    for (std::size_t at = 0; at < row_.size(); at += detail::kPackedPointSize)
      detail::pack_empty_point(row_.data() + at);
  }
  void finish() override { flush_row(); }

  std::string header() const override {
    std::string names, sizes, types, counts;
    for (const auto& f : detail::written_fields()) {
      names += " " + f.name;
      sizes += fmt::format(" {}", detail::scalar_size(f.type));
      types += fmt::format(" {}", pcd_type_letter(f.type));
      counts += " 1";
    }
    const std::uint64_t width = organized_ ? static_cast<std::uint64_t>(rays_) : points_;
    const std::uint64_t height = organized_ ? rows_ : 1;
    return fmt::format(
        "{}VERSION 0.7\nFIELDS{}\nSIZE{}\nTYPE{}\nCOUNT{}\nWIDTH {}\nHEIGHT {}\n"
        "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {}\nDATA binary\n",
        kComment, names, sizes, types, counts, width, height, width * height);
  }

  bool organized_;
  int rays_;
  bool in_row_ = false;
  std::uint64_t rows_ = 0;
  std::vector<std::uint8_t> row_;
};

struct PcdHeader {
  std::vector<detail::CloudField> fields;  // first element of each field
  std::vector<int> counts;
  std::size_t stride = 0;
  std::uint64_t points = 0;
  std::string data;
  std::size_t body = 0;
};

std::vector<std::string> words_of(std::istringstream& in) {
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// A SIZE or COUNT word; 0 (refused by the caller) unless it is a number 1..65535.
int small_number(const std::string& word) {
  int v = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), v);
  return ec == std::errc() && end == word.data() + word.size() && v > 0 && v <= 65535 ? v : 0;
}

PcdHeader parse_pcd_header(const std::string& data, const std::string& file) {
  const auto fail = [&](int line, const std::string& what) {
    return FormatError(fmt::format("{}: header line {}: {}", file, line, what));
  };
  PcdHeader h;
  std::vector<std::string> names, sizes, types, counts;
  std::optional<std::uint64_t> width, height, points;
  std::size_t pos = 0;
  int line_no = 0;
  while (h.data.empty()) {
    const auto eol = data.find('\n', pos);
    ++line_no;
    if (std::min(eol, data.size()) - pos > detail::kMaxHeaderLine)
      throw fail(line_no, fmt::format("longer than {} bytes", detail::kMaxHeaderLine));
    if (eol == std::string::npos) throw FormatError(file + ": not a PCD file (no DATA line)");
    std::istringstream in(data.substr(pos, eol - pos));
    pos = eol + 1;
    std::string key;
    if (!(in >> key) || key[0] == '#') continue;
    auto words = words_of(in);
    const auto number = [&]() -> std::uint64_t {
      if (words.size() != 1) throw fail(line_no, key + " needs one count");
      return detail::header_count(words[0], data.size(), file, key);
    };
    if (key == "FIELDS")
      names = words;
    else if (key == "SIZE")
      sizes = words;
    else if (key == "TYPE")
      types = words;
    else if (key == "COUNT")
      counts = words;
    else if (key == "WIDTH")
      width = number();
    else if (key == "HEIGHT")
      height = number();
    else if (key == "POINTS")
      points = number();
    else if (key == "DATA")
      h.data = words.empty() ? "?" : words[0];
    else if (key != "VERSION" && key != "VIEWPOINT")
      throw fail(line_no, "unknown key '" + key + "'");
  }
  h.body = pos;
  if (h.data == "binary_compressed") {
    throw FormatError(file +
                      ": binary_compressed PCD is not supported; convert it with "
                      "'pcl_convert_pcd_ascii_binary IN OUT 1' (binary)");
  }
  if (h.data != "ascii" && h.data != "binary") throw FormatError(file + ": unknown DATA '" + h.data + "'");
  if (counts.empty()) counts.assign(names.size(), "1");
  if (names.empty() || sizes.size() != names.size() || types.size() != names.size() ||
      counts.size() != names.size()) {
    throw FormatError(
        fmt::format("{}: FIELDS, SIZE, TYPE and COUNT must have the same length ({}, {}, {}, {})", file,
                    names.size(), sizes.size(), types.size(), counts.size()));
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int size = small_number(sizes[i]);
    const int count = small_number(counts[i]);
    const auto type = types[i].size() == 1 ? pcd_type(types[i][0], size) : std::nullopt;
    if (!type || count < 1) {
      throw FormatError(fmt::format("{}: field '{}': unsupported TYPE {} SIZE {} COUNT {}", file, names[i],
                                    types[i], sizes[i], counts[i]));
    }
    h.fields.push_back({names[i], *type, h.stride});
    h.counts.push_back(count);
    h.stride += static_cast<std::size_t>(size) * static_cast<std::size_t>(count);
  }
  if (!width || !height) throw FormatError(file + ": header has no WIDTH or HEIGHT");
  // Each at most the file's size: the product fits in 64 bits only when checked.
  std::uint64_t cells = 0;
  if (__builtin_mul_overflow(*width, *height, &cells) || cells > data.size()) {
    throw FormatError(fmt::format("{}: WIDTH x HEIGHT = {} x {} is more than the file's {} bytes can hold",
                                  file, *width, *height, data.size()));
  }
  h.points = points.value_or(cells);
  if (points && cells != *points) {
    throw FormatError(
        fmt::format("{}: POINTS {} is not WIDTH x HEIGHT = {}", file, *points, *width * *height));
  }
  return h;
}

}  // namespace

std::unique_ptr<CloudWriter> detail::make_pcd_writer(const std::filesystem::path& path,
                                                     const CloudWriterOptions& options) {
  return std::make_unique<PcdWriter>(path, options);
}

std::vector<CloudPoint> read_pcd(const std::filesystem::path& path, CloudFieldSet* fields) {
  const std::string file = path.string();
  const std::string data = read_text_file(path);
  const PcdHeader h = parse_pcd_header(data, file);
  const detail::PointLayout layout(h.fields, file, "point");
  if (fields != nullptr) *fields = layout.field_set();
  std::vector<CloudPoint> points;
  if (h.data == "binary") {
    const std::size_t have = data.size() - h.body;
    if (have / h.stride < h.points) {
      throw FormatError(fmt::format("{}: truncated: {} points of {} bytes need {} bytes, the file holds {}",
                                    file, h.points, h.stride, h.points * h.stride, have));
    }
    points.reserve(h.points);
    const auto* base = reinterpret_cast<const std::uint8_t*>(data.data()) + h.body;
    for (std::uint64_t i = 0; i < h.points; ++i) {
      const CloudPoint p = layout.decode(base + i * h.stride, false, i);
      if (detail::finite_xyz(p)) points.push_back(p);
    }
    return points;
  }
  std::size_t pos = h.body;
  std::vector<double> values(h.fields.size());
  for (std::uint64_t i = 0; i < h.points; ++i) {
    if (pos >= data.size())
      throw FormatError(fmt::format("{}: truncated: {} points expected, {} found", file, h.points, i));
    auto eol = data.find('\n', pos);
    if (eol == std::string::npos) eol = data.size();
    const char* p = data.data() + pos;
    const char* end = data.data() + eol;
    pos = eol + 1;
    for (std::size_t f = 0; f < h.fields.size(); ++f) {
      for (int c = 0; c < h.counts[f]; ++c) {
        while (p < end && (*p == ' ' || *p == '\t')) ++p;
        double v = 0;
        const auto [next, ec] = std::from_chars(p, end, v);
        if (ec != std::errc())
          throw FormatError(
              fmt::format("{}: point {}: field '{}' is not a number", file, i, h.fields[f].name));
        if (c == 0) values[f] = v;
        p = next;
      }
    }
    const CloudPoint point = layout.decode(values, i);
    if (detail::finite_xyz(point)) points.push_back(point);
  }
  return points;
}

}  // namespace omniprof
