// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/image_file.hpp"

#include <cstring>
#include <opencv2/core.hpp>
#include <string>

#include "image_decode.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {

Frame read_image(const std::filesystem::path& path, int bit_depth_16) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(name + ": no such image file");
  std::vector<unsigned char> bytes;
  image_decode::read_file(path, bytes);
  cv::Mat image;
  image_decode::decode_grey(name, bytes, image);
  const bool eight = image.depth() == CV_8U;
  if (!eight && (bit_depth_16 < 9 || bit_depth_16 > 16)) {
    throw ConfigError("bit_depth", "a 16-bit image holds 9 to 16 significant bits");
  }
  FrameView layout;
  layout.width = image.cols;
  layout.height = image.rows;
  layout.format = eight ? PixelFormat::Mono8 : PixelFormat::Mono16;
  layout.bit_depth = eight ? 8 : bit_depth_16;
  layout.stride = static_cast<std::ptrdiff_t>(image.cols) * layout.bytes_per_pixel();
  if (!eight && bit_depth_16 < 16) {
    double max_value = 0;
    cv::minMaxLoc(image, nullptr, &max_value);
    if (max_value > layout.max_value()) {
      throw FormatError(name + ": pixel value " + std::to_string(static_cast<int>(max_value)) +
                        " does not fit " + std::to_string(bit_depth_16) + " significant bits");
    }
  }
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(layout.stride) * layout.height);
  const std::size_t row_bytes = static_cast<std::size_t>(layout.stride);
  for (int v = 0; v < image.rows; ++v) std::memcpy(pixels.data() + v * row_bytes, image.ptr(v), row_bytes);
  return Frame(std::move(pixels), layout, FrameInfo{});
}

}  // namespace omniprof
