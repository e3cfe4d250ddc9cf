// SPDX-License-Identifier: BSD-3-Clause
#include "cloud_fields.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "omniprof/core/errors.hpp"

namespace omniprof::detail {
namespace {

static_assert(std::endian::native == std::endian::little, "records are packed as they lie in memory");

template <typename T>
double load(const std::uint8_t* p, bool swap) {
  std::array<std::uint8_t, sizeof(T)> bytes;
  std::memcpy(bytes.data(), p, sizeof(T));
  if (swap) std::reverse(bytes.begin(), bytes.end());
  return static_cast<double>(std::bit_cast<T>(bytes));
}

template <typename T>
std::uint8_t* put(std::uint8_t* out, T value) {
  std::memcpy(out, &value, sizeof value);
  return out + sizeof value;
}

constexpr const char* kMemberNames[] = {"x", "y", "z", "intensity", "ray", "frame", "range_sigma", "time"};

}  // namespace

std::uint64_t header_count(std::string_view word, std::size_t file_bytes, const std::string& file,
                           const std::string& what) {
  std::uint64_t n = 0;
  const char* end = word.data() + word.size();
  const auto [last, ec] = std::from_chars(word.data(), end, n);
  if (word.empty() || word.front() == '-' || ec != std::errc() || last != end) {
    throw FormatError(fmt::format("{}: {} '{}' is not a count", file, what, word));
  }
  if (n > file_bytes) {
    throw FormatError(
        fmt::format("{}: {} {} is more than the file's {} bytes can hold", file, what, n, file_bytes));
  }
  return n;
}

std::size_t scalar_size(ScalarType type) {
  switch (type) {
    case ScalarType::I8:
    case ScalarType::U8:
      return 1;
    case ScalarType::I16:
    case ScalarType::U16:
      return 2;
    case ScalarType::I32:
    case ScalarType::U32:
    case ScalarType::F32:
      return 4;
    default:
      return 8;
  }
}

double read_scalar(const std::uint8_t* p, ScalarType type, bool swap) {
  switch (type) {
    case ScalarType::I8:
      return load<std::int8_t>(p, swap);
    case ScalarType::U8:
      return load<std::uint8_t>(p, swap);
    case ScalarType::I16:
      return load<std::int16_t>(p, swap);
    case ScalarType::U16:
      return load<std::uint16_t>(p, swap);
    case ScalarType::I32:
      return load<std::int32_t>(p, swap);
    case ScalarType::U32:
      return load<std::uint32_t>(p, swap);
    case ScalarType::I64:
      return load<std::int64_t>(p, swap);
    case ScalarType::U64:
      return load<std::uint64_t>(p, swap);
    case ScalarType::F32:
      return load<float>(p, swap);
    case ScalarType::F64:
      return load<double>(p, swap);
  }
  return 0;
}

const std::vector<CloudField>& written_fields() {
  static const std::vector<CloudField> fields = {
      {"x", ScalarType::F32, 0},
      {"y", ScalarType::F32, 4},
      {"z", ScalarType::F32, 8},
      {"intensity", ScalarType::F32, 12},
      {"ray", ScalarType::I32, 16},
      {"frame", ScalarType::I32, 20},
      {"range_sigma", ScalarType::F32, 24},
      {"time", ScalarType::F64, 28},
  };
  return fields;
}

void pack_points(std::span<const CloudPoint> points, std::uint8_t* out) {
  for (const CloudPoint& p : points) {
    out = put(out, p.x);
    out = put(out, p.y);
    out = put(out, p.z);
    out = put(out, p.intensity);
    out = put(out, p.ray);
    out = put(out, static_cast<std::int32_t>(p.frame));
    out = put(out, p.range_sigma);
    out = put(out, static_cast<double>(p.time_ns) * 1e-9);
  }
}

void pack_empty_point(std::uint8_t* out) {
  CloudPoint empty;
  empty.x = empty.y = empty.z = std::numeric_limits<float>::quiet_NaN();
  pack_points(std::span(&empty, 1), out);
}

PointLayout::PointLayout(std::vector<CloudField> fields, std::string file, std::string record)
    : fields_(std::move(fields)), file_(std::move(file)), record_(std::move(record)) {
  for (int m = 0; m < kMembers; ++m) {
    const auto it = std::find_if(fields_.begin(), fields_.end(),
                                 [&](const CloudField& f) { return f.name == kMemberNames[m]; });
    index_[m] = it == fields_.end() ? -1 : static_cast<int>(it - fields_.begin());
  }
  if (index_[X] < 0 || index_[Y] < 0 || index_[Z] < 0) {
    throw FormatError(file_ + ": the points have no x, y, z fields");
  }
}

template <typename T>
T PointLayout::index_value(double value, Member member, std::uint64_t index) const {
  // Out-of-range float-to-int conversion is undefined: check before converting.
  if (!(value >= static_cast<double>(std::numeric_limits<T>::min()) &&
        value <= static_cast<double>(std::numeric_limits<T>::max()) && value == std::floor(value))) {
    throw FormatError(fmt::format("{}: {} {}: {} = {} is not a valid index", file_, record_, index,
                                  kMemberNames[member], value));
  }
  return static_cast<T>(value);
}

template <typename Get>
CloudPoint PointLayout::assemble(Get&& value, std::uint64_t index) const {
  const auto get = [&](Member m) { return index_[m] < 0 ? 0.0 : value(index_[m]); };
  CloudPoint p;
  p.x = static_cast<float>(get(X));
  p.y = static_cast<float>(get(Y));
  p.z = static_cast<float>(get(Z));
  p.intensity = static_cast<float>(get(Intensity));
  p.ray = index_value<std::int32_t>(get(Ray), Ray, index);
  p.frame = index_value<std::uint32_t>(get(Frame), Frame, index);
  p.range_sigma = static_cast<float>(get(RangeSigma));
  // Seconds to nanoseconds; beyond int64 (+-292 years) or not finite is no time at all.
  const double t = std::round(get(Time) * 1e9);
  p.time_ns = std::abs(t) < 9.2e18 ? static_cast<std::int64_t>(t) : 0;
  return p;
}

CloudPoint PointLayout::decode(const std::uint8_t* bytes, bool swap, std::uint64_t index) const {
  return assemble(
      [&](int i) {
        const CloudField& f = fields_[static_cast<std::size_t>(i)];
        return read_scalar(bytes + f.offset, f.type, swap);
      },
      index);
}

CloudPoint PointLayout::decode(std::span<const double> values, std::uint64_t index) const {
  return assemble([&](int i) { return values[static_cast<std::size_t>(i)]; }, index);
}

}  // namespace omniprof::detail
