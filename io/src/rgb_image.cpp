// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/rgb_image.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"

namespace omniprof {

RgbImage::RgbImage(int w, int h, Rgb fill) : width(w), height(h) {
  if (w <= 0 || h <= 0)
    throw ConfigError("image", "size must be positive, got " + std::to_string(w) + " x " + std::to_string(h));
  pixels.resize(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < pixels.size(); i += 3) {
    pixels[i] = fill.r;
    pixels[i + 1] = fill.g;
    pixels[i + 2] = fill.b;
  }
}

Rgb RgbImage::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return {pixels[i], pixels[i + 1], pixels[i + 2]};
}

void RgbImage::set(int x, int y, Rgb c) {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  pixels[i] = c.r;
  pixels[i + 1] = c.g;
  pixels[i + 2] = c.b;
}

std::vector<std::uint8_t> encode_png(const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw ConfigError("image", "pixel buffer does not match its " + std::to_string(image.width) + " x " +
                                   std::to_string(image.height) + " size");
  }
  // cv::Mat wants a mutable pointer; the data is only read.
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    throw IoError("PNG encoding failed");
  }
  return png;
}

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  const auto png = encode_png(image);
  AtomicFile file(path);
  file.write(png.data(), png.size());
  file.commit();
}

}  // namespace omniprof
