// SPDX-License-Identifier: BSD-3-Clause
// The raw frame container's writer: record layout, every kind of caller memory, direct I/O.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/raw_frames.hpp"

namespace fs = std::filesystem;
using namespace omniprof;

namespace {

class TempFile {
 public:
  TempFile()
      : path_(fs::temp_directory_path() /
              ("omniprof-raw-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++) + ".raw")) {}
  ~TempFile() { fs::remove(path_); }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

/// Where the caller's pixels sit: page-aligned and packed (written without a copy),
/// off by one byte, or rows with a gap between them.
enum class Memory { Aligned, Misaligned, Strided };

/// A frame in memory laid out as asked; pixel (u, v) of frame k is a function of all three.
class TestFrame {
 public:
  TestFrame(int width, int height, PixelFormat format, Memory memory, int k) {
    const int bpp = format == PixelFormat::Mono8 ? 1 : 2;
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(width) * bpp;
    const std::ptrdiff_t stride = memory == Memory::Strided ? row + 13 : row;
    const std::size_t offset = memory == Memory::Misaligned ? 1 : 0;
    const std::size_t bytes = offset + stride * height;  // allocate_aligned rounds up
    memory_ = allocate_aligned(bytes);
    std::memset(memory_.get(), 0xAB, bytes);
    view_ = {memory_.get() + offset, width, height, stride, format, bpp == 1 ? 8 : 12};
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const int value = (u * 7 + v * 13 + k * 31) % (bpp == 1 ? 256 : 4096);
        auto* p = memory_.get() + offset + v * stride + u * bpp;
        p[0] = static_cast<std::uint8_t>(value);
        if (bpp == 2) p[1] = static_cast<std::uint8_t>(value >> 8);
      }
    }
  }
  const FrameView& view() const { return view_; }

  /// The pixels packed row after row, as the container holds them.
  std::vector<std::uint8_t> packed() const {
    const std::size_t row = static_cast<std::size_t>(view_.width) * view_.bytes_per_pixel();
    std::vector<std::uint8_t> out(row * view_.height);
    for (int v = 0; v < view_.height; ++v) std::memcpy(out.data() + v * row, view_.row8(v), row);
    return out;
  }

 private:
  AlignedBytes memory_;
  FrameView view_;
};

bool file_system_takes_direct_io(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_DIRECT | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  ::close(fd);
  fs::remove(path);
  return true;
}

struct Case {
  int width;
  int height;
  PixelFormat format;
  Memory memory;
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  static const char* const memory[] = {"aligned", "misaligned", "strided"};
  return std::to_string(c.width) + "x" + std::to_string(c.height) +
         (c.format == PixelFormat::Mono8 ? "_mono8_" : "_mono16_") + memory[static_cast<int>(c.memory)];
}

class RawWriterLayouts : public ::testing::TestWithParam<Case> {};

TEST_P(RawWriterLayouts, EveryRecordIsAlignedAndReadsBackExactly) {
  const Case c = GetParam();
  TempFile file;
  const bool direct = file_system_takes_direct_io(file.path());
  std::vector<TestFrame> frames;
  {
    RawFrameWriter writer(file.path());
    for (int k = 0; k < 3; ++k) {
      frames.emplace_back(c.width, c.height, c.format, c.memory, k);
      writer.write(frames.back().view(), {.index = static_cast<std::uint64_t>(100 + k),
                                          .device_timestamp_ns = 7 * k - 3,
                                          .host_timestamp_ns = 1'000'000'000LL * k,
                                          .status = k == 2 ? FrameStatus::Incomplete : FrameStatus::Ok});
    }
    // No fall-back to the page cache where the file system supports direct I/O.
    EXPECT_EQ(writer.direct(), direct);
    writer.close();
  }
  EXPECT_EQ(fs::file_size(file.path()) % RawFrameWriter::kAlignment, 0u);
  RawFrameReader reader(file.path());
  ASSERT_EQ(reader.size(), 3u);
  EXPECT_EQ(reader.trailing_bytes(), 0u);
  for (int k = 0; k < 3; ++k) {
    const RawRecord& r = reader.records()[k];
    EXPECT_EQ(r.header_offset % RawFrameWriter::kAlignment, 0u);
    EXPECT_EQ(r.offset % RawFrameWriter::kAlignment, 0u);
    EXPECT_EQ(r.width, c.width);
    EXPECT_EQ(r.height, c.height);
    EXPECT_EQ(r.format, c.format);
    EXPECT_EQ(r.info.index, static_cast<std::uint64_t>(100 + k));
    EXPECT_EQ(r.info.device_timestamp_ns, 7 * k - 3);
    EXPECT_EQ(r.info.host_timestamp_ns, 1'000'000'000LL * k);
    EXPECT_EQ(r.info.status, k == 2 ? FrameStatus::Incomplete : FrameStatus::Ok);
    std::vector<std::uint8_t> pixels(r.payload_size);
    reader.read_pixels(k, pixels.data());
    EXPECT_EQ(pixels, frames[k].packed()) << "frame " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sizes, RawWriterLayouts,
    ::testing::Values(Case{64, 48, PixelFormat::Mono8, Memory::Aligned},   // 3072 bytes: one partial block
                      Case{64, 64, PixelFormat::Mono8, Memory::Aligned},   // exactly one block
                      Case{2048, 9, PixelFormat::Mono8, Memory::Aligned},  // whole blocks and a partial one
                      Case{2048, 9, PixelFormat::Mono8, Memory::Misaligned},  // copied through staging
                      Case{2048, 9, PixelFormat::Mono8, Memory::Strided},
                      Case{1000, 7, PixelFormat::Mono16, Memory::Aligned},
                      Case{1000, 7, PixelFormat::Mono16, Memory::Strided}),
    case_name);

// Containers from before the header took a whole block (64-byte headers, pixels right after)
// are read through each record's header size.
TEST(RawReader, ReadsRecordsWithShortHeaders) {
  TempFile file;
  constexpr int kW = 40, kH = 3;
  std::vector<std::uint8_t> bytes(4096, 0);
  std::memcpy(bytes.data(), "OMNIPROF-RAW/1\n", 16);
  const std::uint32_t header_size = 4096, alignment = 4096;
  std::memcpy(bytes.data() + 16, &header_size, 4);
  std::memcpy(bytes.data() + 20, &alignment, 4);
  for (std::uint64_t k = 0; k < 2; ++k) {
    std::uint8_t h[64] = {};
    const std::uint32_t magic = 0x5246504F;
    const std::uint16_t size = 64;
    const std::uint32_t w = kW, hh = kH;
    const std::uint64_t payload = kW * kH, record = 4096;
    const std::int64_t t = 1000 + static_cast<std::int64_t>(k);
    std::memcpy(h, &magic, 4);
    std::memcpy(h + 4, &size, 2);
    h[7] = 8;
    std::memcpy(h + 8, &k, 8);
    std::memcpy(h + 16, &t, 8);
    std::memcpy(h + 24, &t, 8);
    std::memcpy(h + 32, &w, 4);
    std::memcpy(h + 36, &hh, 4);
    std::memcpy(h + 40, &payload, 8);
    std::memcpy(h + 48, &record, 8);
    std::uint32_t fnv = 2166136261u;
    for (int i = 0; i < 60; ++i) fnv = (fnv ^ h[i]) * 16777619u;
    std::memcpy(h + 60, &fnv, 4);
    const std::size_t at = bytes.size();
    bytes.resize(at + record, 0);
    std::memcpy(bytes.data() + at, h, 64);
    for (std::size_t i = 0; i < payload; ++i) bytes[at + 64 + i] = static_cast<std::uint8_t>(i + k);
  }
  std::ofstream(file.path(), std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  RawFrameReader reader(file.path());
  ASSERT_EQ(reader.size(), 2u);
  EXPECT_EQ(reader.records()[1].offset, 4096u + 4096u + 64u);
  EXPECT_EQ(reader.records()[1].info.device_timestamp_ns, 1001);
  std::vector<std::uint8_t> pixels(kW * kH);
  reader.read_pixels(1, pixels.data());
  EXPECT_EQ(pixels[0], 1);
  EXPECT_EQ(pixels[kW * kH - 1], static_cast<std::uint8_t>(kW * kH));
}

TEST(RawWriter, RefusesAnInvalidViewAndAClosedFile) {
  TempFile file;
  RawFrameWriter writer(file.path());
  EXPECT_THROW(writer.write(FrameView{}, {}), ConfigError);
  const TestFrame frame(64, 48, PixelFormat::Mono8, Memory::Aligned, 0);
  writer.close();
  EXPECT_THROW(writer.write(frame.view(), {}), IoError);
  EXPECT_EQ(writer.frames(), 0u);
}

// A damaged file header is named as such, not read as "no frames"; a record claiming a
// huge size ends the index instead of wrapping the offset around.
TEST(RawReader, DamagedHeadersAreNamed) {
  TempFile file;
  {
    RawFrameWriter writer(file.path());
    const TestFrame frame(64, 48, PixelFormat::Mono8, Memory::Aligned, 0);
    writer.write(frame.view(), {});
    writer.write(frame.view(), {});
    writer.close();
  }
  std::vector<char> good(fs::file_size(file.path()));
  std::ifstream(file.path(), std::ios::binary).read(good.data(), static_cast<std::streamsize>(good.size()));
  const auto write_with = [&](std::size_t at, std::uint64_t value, std::size_t width, std::size_t keep) {
    std::vector<char> bytes(good.begin(),
                            good.begin() + static_cast<std::ptrdiff_t>(std::min(keep, good.size())));
    if (at + width <= bytes.size()) std::memcpy(bytes.data() + at, &value, width);
    std::ofstream(file.path(), std::ios::binary | std::ios::trunc)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  };
  for (const std::uint64_t header_size : {0ull, 16ull, 0xffffffffull}) {
    write_with(16, header_size, 4, good.size());
    try {
      RawFrameReader reader(file.path());
      ADD_FAILURE() << "header size " << header_size << " accepted";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("damaged file header"), std::string::npos) << e.what();
    }
  }
  write_with(0, 0, 0, 1000);  // shorter than the 4 KiB header block
  EXPECT_THROW(RawFrameReader{file.path()}, FormatError);
  // The first record's size field (at 48 in its header, which starts at 4096) set huge: the
  // checksum no longer matches, so that record and everything after is a damaged tail.
  write_with(4096 + 48, ~0ull, 8, good.size());
  const RawFrameReader reader(file.path());
  EXPECT_EQ(reader.size(), 0u);
  EXPECT_EQ(reader.trailing_bytes(), good.size() - 4096);
}

}  // namespace
