// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/image_format.hpp"

#include "omniprof/core/errors.hpp"

namespace omniprof {

ImageFormat parse_image_format(std::string_view name) {
  if (name == "png") return ImageFormat::Png;
  if (name == "pgm") return ImageFormat::Pgm;
  if (name == "tiff" || name == "tif") return ImageFormat::Tiff;
  if (name == "raw") return ImageFormat::Raw;
  throw ConfigError("format", "unknown frame format '" + std::string(name) + "' (png, pgm, tiff, raw)");
}

std::string to_string(ImageFormat format) {
  switch (format) {
    case ImageFormat::Png:
      return "png";
    case ImageFormat::Pgm:
      return "pgm";
    case ImageFormat::Tiff:
      return "tiff";
    case ImageFormat::Raw:
      return "raw";
  }
  return "png";
}

}  // namespace omniprof
