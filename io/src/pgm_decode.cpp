// SPDX-License-Identifier: BSD-3-Clause
#include "pgm_decode.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "omniprof/core/errors.hpp"

namespace omniprof::image_decode {
namespace {

using Bytes = std::span<const unsigned char>;

bool is_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Whitespace and comments, then a decimal number; `what` names it in the error.
std::uint32_t number(const std::string& name, Bytes b, std::size_t& at, const char* what) {
  while (at < b.size() && (is_space(b[at]) || b[at] == '#')) {
    if (b[at] == '#') {
      while (at < b.size() && b[at] != '\n') ++at;
    } else {
      ++at;
    }
  }
  const std::size_t start = at;
  std::uint64_t v = 0;
  while (at < b.size() && b[at] >= '0' && b[at] <= '9') {
    if (at - start == 10) throw FormatError(fmt::format("{}: PGM {} has more than 10 digits", name, what));
    v = v * 10 + (b[at++] - '0');
  }
  if (at == start) throw FormatError(fmt::format("{}: PGM header without its {}", name, what));
  if (at == b.size() || !is_space(b[at])) {
    throw FormatError(fmt::format("{}: PGM {} is not followed by whitespace", name, what));
  }
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(v, ~0u));
}

}  // namespace

PgmHeader pgm_header(const std::string& name, Bytes b) {
  if (b.size() < 3 || b[0] != 'P' || b[1] != '5') {
    const char kind = b.size() >= 2 ? static_cast<char>(b[1]) : '?';
    throw FormatError(fmt::format("{}: Netpbm P{} is not a binary grey PGM (P5)", name, kind));
  }
  if (!is_space(b[2])) throw FormatError(name + ": PGM magic P5 is not followed by whitespace");
  PgmHeader h;
  std::size_t at = 2;
  h.size.width = number(name, b, at, "width");
  h.size.height = number(name, b, at, "height");
  h.maxval = number(name, b, at, "maxval");
  if (h.maxval == 0 || h.maxval > 65535) {
    throw FormatError(fmt::format("{}: PGM maxval {} is outside 1..65535", name, h.maxval));
  }
  h.data = at + 1;  // exactly one whitespace byte ends the header
  return h;
}

void decode_pgm(const std::string& name, Bytes b, const PgmHeader& h, cv::Mat& image) {
  const bool wide = h.maxval > 255;
  const std::size_t row = std::size_t{h.size.width} * (wide ? 2 : 1);
  const std::size_t need = row * h.size.height;
  if (b.size() - h.data < need) {
    throw FormatError(
        fmt::format("{}: PGM is truncated: {} of its {} pixel bytes", name, b.size() - h.data, need));
  }
  const int rows = static_cast<int>(h.size.height);
  const int cols = static_cast<int>(h.size.width);
  image.create(rows, cols, wide ? CV_16UC1 : CV_8UC1);
  const unsigned char* src = b.data() + h.data;
  for (int y = 0; y < rows; ++y, src += row) {
    if (!wide) {
      std::copy_n(src, row, image.ptr<unsigned char>(y));
      continue;
    }
    auto* dst = image.ptr<std::uint16_t>(y);
    for (int x = 0; x < cols; ++x) dst[x] = static_cast<std::uint16_t>(src[2 * x] << 8 | src[2 * x + 1]);
  }
}

}  // namespace omniprof::image_decode
