// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Binary grey PGM (P5), read by us: cv::imdecode, given a file that only looks like
// Netpbm, goes on to try every codec Debian's OpenCV carries (GDCM among them, which
// allocates gigabytes and leaves temporary files in /tmp).
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>

#include "image_decode.hpp"

namespace omniprof::image_decode {

struct PgmHeader {
  ImageSize size;
  std::uint32_t maxval = 0;  ///< 1..65535; above 255 the samples are 16-bit big-endian
  std::size_t data = 0;      ///< offset of the first pixel
};

/// Parses a P5 header strictly (magic, whitespace, width, height, maxval, one whitespace
/// byte; '#' comments between the numbers). Throws FormatError naming `name`.
PgmHeader pgm_header(const std::string& name, std::span<const unsigned char> bytes);

/// Copies the pixels after `header` into `image` (CV_8UC1 or CV_16UC1); a file shorter
/// than its header states is a FormatError.
void decode_pgm(const std::string& name, std::span<const unsigned char> bytes, const PgmHeader& header,
                cv::Mat& image);

}  // namespace omniprof::image_decode
