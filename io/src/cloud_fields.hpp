// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Private: the per-point fields OmniProf writes (one table for PLY and PCD), and the
// mapping of any reader's field set (what PCL and Open3D write) onto CloudPoint.
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "omniprof/core/cloud_point.hpp"
#include "omniprof/io/cloud_reader.hpp"

namespace omniprof::detail {

enum class ScalarType : unsigned char { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };

std::size_t scalar_size(ScalarType type);
/// Reads one value of `type` at `p` (byte-swapped when `swap`), as a double.
double read_scalar(const std::uint8_t* p, ScalarType type, bool swap);

struct CloudField {
  std::string name;
  ScalarType type = ScalarType::F32;
  std::size_t offset = 0;  ///< within a binary record
};

/// The fields OmniProf writes, in record order: x y z intensity (float), ray frame
/// (int32: Open3D skips unsigned 32-bit properties), range_sigma (float), time
/// (float64, seconds of the frame's timestamp).
const std::vector<CloudField>& written_fields();
constexpr std::size_t kPackedPointSize = 36;
/// Packs points into `out` (kPackedPointSize bytes each, little-endian).
void pack_points(std::span<const CloudPoint> points, std::uint8_t* out);
/// A packed record whose coordinates are NaN (no peak on that ray of an organised cloud).
void pack_empty_point(std::uint8_t* out);

/// Longest header line the PLY and PCD readers take: a file without line breaks in its
/// first bytes is not a cloud.
constexpr std::size_t kMaxHeaderLine = 4096;

/// A header's element or point count: decimal digits only, and no more records than the
/// file has bytes, so that sizes computed from it cannot wrap. Throws FormatError
/// naming `file` and `what` ("element vertex", "POINTS").
std::uint64_t header_count(std::string_view word, std::size_t file_bytes, const std::string& file,
                           const std::string& what);

/// False for a point with a NaN or infinite coordinate: no point (an organised cloud's
/// empty cell, as OmniProf's PCD and Open3D's PLY and PCD hold them); readers leave it out.
inline bool finite_xyz(const CloudPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

/// Which field of a file fills which CloudPoint member; x, y and z are required, the
/// others are optional (zero when absent), fields of other names are ignored.
class PointLayout {
 public:
  /// `file` and `record` ("vertex", "point") name what the errors are about. Throws
  /// FormatError when a coordinate is missing.
  PointLayout(std::vector<CloudField> fields, std::string file, std::string record);
  const std::vector<CloudField>& fields() const { return fields_; }
  /// Which optional members the file fills.
  CloudFieldSet field_set() const {
    return {index_[Intensity] >= 0, index_[Ray] >= 0, index_[Frame] >= 0, index_[RangeSigma] >= 0,
            index_[Time] >= 0};
  }
  /// Record `index` from its binary bytes. Throws FormatError for a ray or frame value
  /// that is not an integer its member holds (a damaged file, not a value to convert).
  CloudPoint decode(const std::uint8_t* bytes, bool swap, std::uint64_t index) const;
  /// Record `index` from one value a field, in field order (ASCII files); throws likewise.
  CloudPoint decode(std::span<const double> values, std::uint64_t index) const;

 private:
  enum Member { X, Y, Z, Intensity, Ray, Frame, RangeSigma, Time, kMembers };
  template <typename Get>
  CloudPoint assemble(Get&& value, std::uint64_t index) const;
  template <typename T>
  T index_value(double value, Member member, std::uint64_t index) const;

  std::vector<CloudField> fields_;
  std::string file_, record_;
  std::array<int, kMembers> index_{};
};

}  // namespace omniprof::detail
