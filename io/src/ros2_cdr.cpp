// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/ros2_cdr.hpp"

#include <bit>
#include <cstring>
#include <limits>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {
constexpr std::size_t kHeader = 4;  // alignment counts from the end of the encapsulation header
static_assert(std::endian::native == std::endian::little, "CdrWriter writes the host's little-endian bytes");
}  // namespace

CdrWriter::CdrWriter(std::vector<std::uint8_t>& out) : out_(out) {
  out_.assign(kHeader, 0);
  out_[1] = 0x01;  // {0x00, 0x01, 0x00, 0x00}: CDR_LE
}

void CdrWriter::align(std::size_t n) {
  const std::size_t pad = (n - (out_.size() - kHeader) % n) % n;
  out_.insert(out_.end(), pad, 0);
}

template <typename T>
void CdrWriter::put(T v) {
  align(sizeof(T));
  const std::size_t at = out_.size();
  out_.resize(at + sizeof(T));
  std::memcpy(out_.data() + at, &v, sizeof(T));
}

// The primitives the inline writers of the header use.
template void CdrWriter::put<std::int32_t>(std::int32_t);
template void CdrWriter::put<std::uint32_t>(std::uint32_t);
template void CdrWriter::put<float>(float);
template void CdrWriter::put<double>(double);

void CdrWriter::write_sequence_length(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max()) throw DomainError("CDR sequence longer than 2^32 - 1");
  write_u32(static_cast<std::uint32_t>(n));
}

void CdrWriter::write_string(std::string_view s) {
  write_sequence_length(s.size() + 1);
  out_.insert(out_.end(), s.begin(), s.end());
  out_.push_back(0);
}

void CdrWriter::write_bytes(std::span<const std::uint8_t> bytes) {
  write_sequence_length(bytes.size());
  out_.insert(out_.end(), bytes.begin(), bytes.end());
}

std::span<std::uint8_t> CdrWriter::write_bytes(std::size_t n) {
  write_sequence_length(n);
  const std::size_t at = out_.size();
  out_.resize(at + n);
  return {out_.data() + at, n};
}

}  // namespace omniprof
