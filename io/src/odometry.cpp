// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/odometry.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "csv.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"

namespace omniprof {
namespace {
constexpr std::array<const char*, 8> kColumns = {"timestamp_ns", "x", "y", "z", "qw", "qx", "qy", "qz"};
// Farther from the world origin than any survey (10,000 km), a position is a corrupt value:
// kept, it would turn the cloud's float coordinates into infinities.
constexpr double kMaxPosition = 1e7;
}  // namespace

std::vector<PoseSample> read_odometry_csv(const std::filesystem::path& path) {
  detail::CsvReader csv(path);
  std::vector<std::string_view> f;
  if (!csv.next(f))
    throw FormatError(path.string() + ": empty file (expected the header timestamp_ns,x,y,z,qw,qx,qy,qz)");
  bool header_ok = f.size() == kColumns.size();
  for (std::size_t i = 0; header_ok && i < f.size(); ++i) header_ok = f[i] == kColumns[i];
  if (!header_ok) csv.fail("header must be timestamp_ns,x,y,z,qw,qx,qy,qz");

  std::vector<PoseSample> samples;
  while (csv.next(f)) {
    if (f.size() != kColumns.size()) {
      csv.fail("expected 8 fields (timestamp_ns,x,y,z,qw,qx,qy,qz), got " + std::to_string(f.size()));
    }
    PoseSample s;
    s.timestamp_ns = csv.integer(f[0], kColumns[0]);
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = csv.number(f[i + 1], kColumns[i + 1]);
    for (int i = 0; i < 3; ++i) {
      if (std::abs(v[i]) > kMaxPosition) {
        csv.fail(fmt::format("{} = {:.6g} m is beyond any survey (|{}| <= {:.0e} m)", kColumns[i + 1], v[i],
                             kColumns[i + 1], kMaxPosition));
      }
    }
    s.position = {v[0], v[1], v[2]};
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-4) {
      csv.fail(fmt::format("quaternion [qw, qx, qy, qz] has norm {:.6g}, not 1", q.norm()));
    }
    s.rotation = q.normalized();
    if (!samples.empty() && s.timestamp_ns <= samples.back().timestamp_ns) {
      csv.fail(fmt::format("timestamp {} does not increase (previous row has {})", s.timestamp_ns,
                           samples.back().timestamp_ns));
    }
    samples.push_back(s);
  }
  // A header alone is not "no odometry" (that is a missing file): the poses are missing.
  if (samples.empty()) throw FormatError(path.string() + ": holds the header but no samples");
  return samples;
}

void write_odometry_csv(const std::filesystem::path& path, std::span<const PoseSample> samples) {
  // Readers refuse a header without samples; so no writer makes one.
  if (samples.empty()) throw DomainError("no odometry samples to write");
  std::string text = "timestamp_ns,x,y,z,qw,qx,qy,qz\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (i > 0 && s.timestamp_ns <= samples[i - 1].timestamp_ns) {
      throw DomainError(
          fmt::format("odometry sample {} at {} ns does not come after the previous one", i, s.timestamp_ns));
    }
    if (!s.position.allFinite() || !s.rotation.coeffs().allFinite()) {
      throw DomainError(fmt::format("odometry sample {} is not finite", i));
    }
    const Eigen::Quaterniond q = s.rotation.normalized();
    // Shortest round-trip formatting keeps every bit of the poses.
    fmt::format_to(std::back_inserter(text), "{},{},{},{},{},{},{},{}\n", s.timestamp_ns, s.position.x(),
                   s.position.y(), s.position.z(), q.w(), q.x(), q.y(), q.z());
  }
  write_file_atomically(path, text);
}

}  // namespace omniprof
