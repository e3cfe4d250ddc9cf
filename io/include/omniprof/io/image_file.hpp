// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One grey image file (8- or 16-bit PGM, PNG, TIFF) as a frame that owns its pixels.
#include <filesystem>

#include "omniprof/core/frame.hpp"

namespace omniprof {

/// Loads `path` unchanged. 16-bit images get `bit_depth_16` significant bits (10..16)
/// when no more is known. Throws IoError when the file is missing and FormatError naming
/// the file when it is corrupt, not grey, or neither 8 nor 16 bit (or its values exceed
/// the stated depth).
Frame read_image(const std::filesystem::path& path, int bit_depth_16 = 16);

}  // namespace omniprof
