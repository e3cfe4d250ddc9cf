// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// An owned 8-bit RGB picture (figures, point-cloud views) and its PNG output.
// Kept free of OpenCV types so that the public headers need no OpenCV.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace omniprof {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< row-major, 3 bytes a pixel (R, G, B), no padding

  RgbImage() = default;
  RgbImage(int w, int h, Rgb fill = {255, 255, 255});
  Rgb at(int x, int y) const;     ///< no bounds check
  void set(int x, int y, Rgb c);  ///< no bounds check
};

/// PNG bytes (maximum compression: figures are mostly flat colour).
std::vector<std::uint8_t> encode_png(const RgbImage& image);

/// Writes the PNG atomically (temporary name, then rename); throws IoError.
void write_png(const std::filesystem::path& path, const RgbImage& image);

}  // namespace omniprof
