// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Decoding frame images (binary PGM, PNG, TIFF) with every size checked before OpenCV
// allocates: a crafted header can otherwise make the decoder reserve gigabytes.
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace omniprof::image_decode {

/// No frame image may claim more pixels (64 Mpx: 128 MB at 16 bit, several times the
/// largest profilometer camera) or a longer side.
inline constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 26;
inline constexpr std::uint32_t kMaxSide = std::uint32_t{1} << 16;

struct ImageSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  friend bool operator==(const ImageSize&, const ImageSize&) = default;
};

/// The size a PNG, PGM or TIFF header states, bounds-checked (also TIFF tile sizes).
/// Throws FormatError naming `name` for any other content, a truncated header or a size
/// beyond the limits.
ImageSize header_size(const std::string& name, std::span<const unsigned char> bytes);

/// Reads the whole file into `bytes` (reusing its capacity); a file larger than any
/// image within the limits could be is refused before reading.
void read_file(const std::filesystem::path& path, std::vector<unsigned char>& bytes);

/// Decodes `bytes` into `image` (released first, so a failed decode never leaves the
/// previous frame). Checks the header (and, when given, that it states `expected`),
/// then that the image is grey with 8- or 16-bit pixels. Throws FormatError naming `name`.
void decode_grey(const std::string& name, std::span<const unsigned char> bytes, cv::Mat& image,
                 std::optional<ImageSize> expected = std::nullopt);

}  // namespace omniprof::image_decode
