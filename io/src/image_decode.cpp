// SPDX-License-Identifier: BSD-3-Clause
#include "image_decode.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "omniprof/core/errors.hpp"
#include "pgm_decode.hpp"

namespace omniprof::image_decode {
namespace {

using Bytes = std::span<const unsigned char>;

std::uint32_t big_endian32(Bytes b, std::size_t at) {
  return std::uint32_t{b[at]} << 24 | std::uint32_t{b[at + 1]} << 16 | std::uint32_t{b[at + 2]} << 8 |
         b[at + 3];
}

ImageSize png_size(const std::string& name, Bytes b) {
  if (b.size() < 24 || std::memcmp(b.data() + 12, "IHDR", 4) != 0) {
    throw FormatError(name + ": PNG without its IHDR header (truncated or damaged)");
  }
  return {big_endian32(b, 16), big_endian32(b, 20)};
}

// Classic TIFF: the first directory's ImageWidth/ImageLength; tile sizes are checked too,
// since the decoder allocates per tile.
ImageSize tiff_size(const std::string& name, Bytes b) {
  const bool little = b[0] == 'I';
  const auto u16 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(little ? b[at] | b[at + 1] << 8 : b[at] << 8 | b[at + 1]);
  };
  const auto u32 = [&](std::size_t at) {
    return little ? u16(at) | u16(at + 2) << 16 : u16(at) << 16 | u16(at + 2);
  };
  if (u16(2) != 42) throw FormatError(name + ": TIFF variant not supported (only classic TIFF, not BigTIFF)");
  const std::uint64_t ifd = u32(4);
  if (ifd + 2 > b.size()) throw FormatError(name + ": TIFF directory lies beyond the end of the file");
  const std::uint32_t entries = u16(ifd);
  if (ifd + 2 + 12ull * entries > b.size()) throw FormatError(name + ": TIFF directory is truncated");
  ImageSize size;
  std::uint32_t rows_per_strip = 0;
  std::uint32_t seen = 0;  // bit per tag 256..258, 277, 278: a tag named twice is a corrupt directory
  for (std::uint32_t k = 0; k < entries; ++k) {
    const std::size_t e = ifd + 2 + 12 * k;
    const std::uint32_t tag = u16(e);
    const std::uint32_t value = u16(e + 2) == 3 ? u16(e + 8) : u32(e + 8);  // SHORT or LONG
    const int bit = tag >= 256 && tag <= 258 ? static_cast<int>(tag - 256)
                    : tag == 277             ? 3
                    : tag == 278             ? 4
                                             : -1;
    if (bit >= 0 && (seen & (1u << bit)) != 0) {
      throw FormatError(fmt::format("{}: TIFF directory names tag {} twice", name, tag));
    }
    if (bit >= 0) seen |= 1u << bit;
    if (tag == 256) size.width = value;
    if (tag == 257) size.height = value;
    if (tag == 278) rows_per_strip = value;
    // The decoder allocates a strip or tile of every sample before it looks at them: a
    // frame image has one sample of 8 or 16 bits a pixel.
    if (tag == 277 && value != 1) {
      throw FormatError(fmt::format("{}: TIFF has {} samples a pixel (a frame image has 1)", name, value));
    }
    if (tag == 258 && value != 8 && value != 16) {
      throw FormatError(
          fmt::format("{}: TIFF has {} bits a sample (a frame image has 8 or 16)", name, value));
    }
    if ((tag == 322 || tag == 323) && (value == 0 || value > kMaxSide)) {
      throw FormatError(fmt::format("{}: TIFF tile side {} is beyond {}", name, value, kMaxSide));
    }
  }
  // The decoder allocates a whole strip (2^32 - 1 is the usual "one strip").
  if (rows_per_strip != 0 && rows_per_strip != ~0u && rows_per_strip > size.height) {
    throw FormatError(
        fmt::format("{}: TIFF strips of {} rows in an image of {}", name, rows_per_strip, size.height));
  }
  return size;
}

ImageSize stated_size(const std::string& name, Bytes b) {
  static constexpr unsigned char kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() >= 8 && std::memcmp(b.data(), kPng, 8) == 0) return png_size(name, b);
  if (b.size() >= 8 && ((b[0] == 'I' && b[1] == 'I') || (b[0] == 'M' && b[1] == 'M')))
    return tiff_size(name, b);
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '7') return pgm_header(name, b).size;
  throw FormatError(name + ": not a PGM, PNG or TIFF image (corrupt or another format)");
}

}  // namespace

ImageSize header_size(const std::string& name, Bytes bytes) {
  const ImageSize s = stated_size(name, bytes);
  if (s.width == 0 || s.height == 0 || s.width > kMaxSide || s.height > kMaxSide ||
      std::uint64_t{s.width} * s.height > kMaxPixels) {
    throw FormatError(fmt::format("{}: header states {} x {} pixels (at most {} per side and {} in all)",
                                  name, s.width, s.height, kMaxSide, kMaxPixels));
  }
  return s;
}

void read_file(const std::filesystem::path& path, std::vector<unsigned char>& bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError("cannot open " + path.string() + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw IoError(path.string() + ": not a regular file");
  }
  // Uncompressed 16-bit at the pixel limit, plus room for headers and metadata.
  constexpr std::uint64_t kMaxBytes = 2 * kMaxPixels + (std::uint64_t{1} << 24);
  if (static_cast<std::uint64_t>(st.st_size) > kMaxBytes) {
    ::close(fd);
    throw FormatError(
        fmt::format("{}: {} bytes is larger than any frame image can be", path.string(), st.st_size));
  }
  bytes.resize(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  bytes.resize(done);
}

void decode_grey(const std::string& name, Bytes bytes, cv::Mat& image, std::optional<ImageSize> expected) {
  image.release();
  if (bytes.empty()) throw FormatError(name + ": empty image file");
  const ImageSize stated = header_size(name, bytes);
  if (expected && stated != *expected) {
    throw FormatError(fmt::format("{}: image is {} x {} but the sensor file says {} x {}", name, stated.width,
                                  stated.height, expected->width, expected->height));
  }
  if (bytes[0] == 'P') {
    decode_pgm(name, bytes, pgm_header(name, bytes), image);
    return;
  }
  // Only a PNG or classic TIFF signature gets here, and those two decoders claim them
  // before any other codec OpenCV carries is asked.
  const cv::Mat encoded(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<unsigned char*>(bytes.data()));
  try {
    image = cv::imdecode(encoded, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw FormatError(name + ": cannot decode the image: " + e.what());
  }
  if (image.empty()) throw FormatError(name + ": not a readable image (corrupt or truncated)");
  if (image.channels() != 1)
    throw FormatError(fmt::format("{}: is not a grey image ({} channels)", name, image.channels()));
  if (image.depth() != CV_8U && image.depth() != CV_16U)
    throw FormatError(name + ": pixels are neither 8 nor 16 bit");
  if (static_cast<std::uint32_t>(image.cols) != stated.width ||
      static_cast<std::uint32_t>(image.rows) != stated.height) {
    throw FormatError(fmt::format("{}: decoded {} x {} but the header states {} x {}", name, image.cols,
                                  image.rows, stated.width, stated.height));
  }
}

}  // namespace omniprof::image_decode
