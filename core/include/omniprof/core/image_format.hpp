// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// How a dataset stores its frames (docs/formats.md).
#include <string>
#include <string_view>

namespace omniprof {

enum class ImageFormat : unsigned char {
  Png,   ///< frames/NNNNNNNN.png, lossless, compressed
  Pgm,   ///< frames/NNNNNNNN.pgm, binary P5
  Tiff,  ///< frames/NNNNNNNN.tiff
  Raw,   ///< frames.raw, the fast container for recording at camera speed
};

/// "png", "pgm", "tiff" (or "tif"), "raw"; throws ConfigError with key "format".
ImageFormat parse_image_format(std::string_view name);
std::string to_string(ImageFormat format);

}  // namespace omniprof
