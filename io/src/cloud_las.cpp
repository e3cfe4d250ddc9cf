// SPDX-License-Identifier: BSD-3-Clause
// LAS 1.4, point data record format 6, uncompressed, with an Extra Bytes VLR for
// range_sigma, ray and the full frame index, and the OGC WKT VLR when a CRS is given.
// Streaming: the header (counts, bounds)
// is written over its reserved bytes on commit.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

#include "cloud_formats.hpp"
#include "crs_wkt.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

constexpr std::size_t kHeaderSize = 375;
constexpr std::size_t kVlrHeaderSize = 54;
constexpr std::size_t kExtraByteDescriptor = 192;

struct ExtraField {
  const char* name;
  std::uint8_t data_type;  // LAS 1.4 Table 24: 5 uint32, 6 int32, 9 float
  const char* description;
};
constexpr std::array<ExtraField, 3> kExtra = {{
    {"range_sigma", 9, "predicted 1-sigma range error, m"},
    {"ray", 6, "ray index"},
    {"frame", 5, "frame index"},
}};
constexpr std::size_t kBaseRecord = 30;  // format 6
constexpr std::size_t kRecord = kBaseRecord + 12;
constexpr std::size_t kExtraBytesVlr = kVlrHeaderSize + kExtra.size() * kExtraByteDescriptor;
// 0.1 mm: every coordinate within +-214 km of the offset fits an int32.
constexpr double kScale = 1e-4;

struct Bytes {
  std::uint8_t* p;
  template <typename T>
  Bytes& num(T v) {
    std::memcpy(p, &v, sizeof v);
    p += sizeof v;
    return *this;
  }
  Bytes& text(std::string_view s, std::size_t width) {
    std::memset(p, 0, width);
    std::memcpy(p, s.data(), std::min(s.size(), width));
    p += width;
    return *this;
  }
  Bytes& skip(std::size_t n) {
    std::memset(p, 0, n);
    p += n;
    return *this;
  }
};

class LasWriter final : public detail::FixedHeaderWriter {
 public:
  LasWriter(const std::filesystem::path& path, const CloudWriterOptions& o)
      : LasWriter(path, o, o.crs.empty() ? std::string() : detail::crs_wkt(o.crs)) {}

  void write(std::span<const CloudPoint> points) override {
    constexpr std::size_t kChunk = 8192;
    for (std::size_t start = 0; start < points.size(); start += kChunk) {
      const auto chunk = points.subspan(start, std::min(kChunk, points.size() - start));
      buffer_.resize(chunk.size() * kRecord);
      std::uint8_t* out = buffer_.data();
      for (const CloudPoint& p : chunk) {
        encode(p, out);
        out += kRecord;
      }
      file_.write(buffer_.data(), buffer_.size());
    }
    points_ += points.size();
  }

 private:
  std::int32_t quantise(double v, int axis) {
    const double q = std::round((v - offset_[axis]) / kScale);
    if (!(std::abs(q) < 2147483647.0)) {
      throw Error(fmt::format("LAS: coordinate {} m is more than 214 km from the first point", v));
    }
    low_[axis] = std::min(low_[axis], v);
    high_[axis] = std::max(high_[axis], v);
    return static_cast<std::int32_t>(q);
  }

  void encode(const CloudPoint& p, std::uint8_t* out) {
    const std::array<double, 3> xyz = {p.x, p.y, p.z};
    if (!offset_set_) {
      for (int a = 0; a < 3; ++a) offset_[a] = std::round(xyz[a]);  // whole metres: readable offsets
      offset_set_ = true;
    }
    // LAS intensity is 16-bit: an 8-bit grey level scaled to the full range.
    const double intensity = std::clamp(std::round(p.intensity * 257.0), 0.0, 65535.0);
    double angle = 360.0 * p.ray / rays_;
    if (angle >= 180.0) angle -= 360.0;
    Bytes b{out};
    b.num(quantise(xyz[0], 0)).num(quantise(xyz[1], 1)).num(quantise(xyz[2], 2));
    b.num(static_cast<std::uint16_t>(intensity));
    b.num(std::uint8_t{0x11});                                     // return 1 of 1
    b.num(std::uint8_t{0});                                        // flags, scanner channel 0
    b.num(std::uint8_t{0});                                        // classification: never classified
    b.num(std::uint8_t{0});                                        // user data
    b.num(static_cast<std::int16_t>(std::lround(angle / 0.006)));  // the ray's angle in the light plane
    b.num(static_cast<std::uint16_t>(p.frame & 0xFFFFu));          // point source: the frame (scan line)
    b.num(static_cast<double>(p.time_ns) * 1e-9);
    b.num(p.range_sigma).num(p.ray).num(p.frame);
  }

  std::string header() const override {
    std::string out(header_size_, '\0');
    Bytes b{reinterpret_cast<std::uint8_t*>(out.data())};
    b.text("LASF", 4).num(std::uint16_t{0});
    b.num(std::uint16_t{1u << 4});  // WKT bit (required for formats 6-10); GPS time: the frame time
    b.skip(16).num(std::uint8_t{1}).num(std::uint8_t{4});
    b.text("OmniProf", 32).text("OmniProf", 32);
    b.num(std::uint16_t{0}).num(std::uint16_t{0});  // creation day and year: not recorded
    b.num(static_cast<std::uint16_t>(kHeaderSize)).num(static_cast<std::uint32_t>(header_size_));
    b.num(std::uint32_t{wkt_.empty() ? 1u : 2u})
        .num(std::uint8_t{6})
        .num(static_cast<std::uint16_t>(kRecord));
    b.skip(4 + 20);  // legacy counts: 0 for format 6
    for (int a = 0; a < 3; ++a) b.num(kScale);
    for (int a = 0; a < 3; ++a) b.num(offset_[a]);
    const bool any = points_ > 0;
    for (int a = 0; a < 3; ++a) b.num(any ? high_[a] : 0.0).num(any ? low_[a] : 0.0);
    b.skip(8 + 8 + 4);                         // no waveforms, no EVLRs
    b.num(points_).num(points_).skip(14 * 8);  // all points are first returns
    b.num(std::uint16_t{0}).text("LASF_Spec", 16).num(std::uint16_t{4});
    b.num(static_cast<std::uint16_t>(kExtra.size() * kExtraByteDescriptor))
        .text("OmniProf per-point fields", 32);
    for (const ExtraField& f : kExtra) {
      b.skip(2)
          .num(f.data_type)
          .num(std::uint8_t{0})
          .text(f.name, 32)
          .skip(4 + 5 * 24)
          .text(f.description, 32);
    }
    if (!wkt_.empty()) {
      b.num(std::uint16_t{0}).text("LASF_Projection", 16).num(std::uint16_t{2112});
      b.num(static_cast<std::uint16_t>(wkt_.size() + 1)).text("OGC coordinate system WKT", 32);
      b.text(wkt_, wkt_.size() + 1);  // NUL-terminated
    }
    return out;
  }

  // The WKT is known before the file is opened: a bad CRS leaves nothing behind.
  LasWriter(const std::filesystem::path& path, const CloudWriterOptions& o, std::string wkt)
      : FixedHeaderWriter(path, point_offset(wkt), ""), rays_(o.rays), wkt_(std::move(wkt)) {
    if (rays_ <= 0) throw ConfigError("rays", "must be > 0");
    if (wkt_.size() >= 65535) throw ConfigError("crs", "its WKT is longer than a LAS record holds");
  }

  // The OGC WKT VLR (LASF_Projection 2112) holds the string and its NUL.
  static std::size_t point_offset(const std::string& wkt) {
    return kHeaderSize + kExtraBytesVlr + (wkt.empty() ? 0 : kVlrHeaderSize + wkt.size() + 1);
  }

  int rays_;
  std::string wkt_;  // empty: no CRS record
  bool offset_set_ = false;
  std::array<double, 3> offset_{};
  std::array<double, 3> low_{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity()};
  std::array<double, 3> high_{-std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity()};
  std::vector<std::uint8_t> buffer_;
};

}  // namespace

std::unique_ptr<CloudWriter> detail::make_las_writer(const std::filesystem::path& path,
                                                     const CloudWriterOptions& options) {
  return std::make_unique<LasWriter>(path, options);
}

}  // namespace omniprof
