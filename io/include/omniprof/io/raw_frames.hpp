// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The raw frame container `frames.raw` (docs/formats.md): a 4 KiB file header,
// then one record a frame, each a header block, the packed pixels and padding to
// the next 4 KiB boundary. Every write is 4 KiB-aligned, so it can bypass the page
// cache (O_DIRECT): the disk takes the pixels straight from the camera's buffer.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "omniprof/core/frame.hpp"

namespace omniprof {

/// Alignment of the container's records and of memory that direct I/O takes as it is.
inline constexpr std::size_t kRawAlignment = 4096;

struct FreeAligned {
  void operator()(std::uint8_t* p) const noexcept;
};
/// Zeroed memory at a kRawAlignment boundary, rounded up to whole blocks: what the writer
/// sends to the disk without a copy (the Aravis driver's stream buffers are such memory).
using AlignedBytes = std::unique_ptr<std::uint8_t[], FreeAligned>;
AlignedBytes allocate_aligned(std::size_t bytes);

/// Appends frames to a container. Each record is complete on disk (as far as the
/// kernel is concerned) before write() returns; a crash can only cut the last one.
/// Pixels at a 4 KiB-aligned address with packed rows go to the disk without a copy;
/// others are copied once into an aligned staging buffer. Where the file system
/// refuses direct I/O the writer falls back to ordinary buffered writes.
class RawFrameWriter {
 public:
  /// Creates (truncates) `path`; throws IoError.
  explicit RawFrameWriter(const std::filesystem::path& path);
  ~RawFrameWriter();  ///< closes; never throws
  RawFrameWriter(const RawFrameWriter&) = delete;
  RawFrameWriter& operator=(const RawFrameWriter&) = delete;

  /// Throws ConfigError for an invalid view, IoError when the disk refuses.
  void write(const FrameView& view, const FrameInfo& info);
  /// Closes the file; throws IoError. Idempotent.
  void close();
  std::uint64_t frames() const { return frames_; }
  /// File offset of the last frame's pixels (RawPixelReader reads them back); 0 before any.
  std::uint64_t last_offset() const { return last_offset_; }
  /// Whether writes bypass the page cache (false after a fall-back).
  bool direct() const { return direct_; }

  /// Alignment of every write's address, length and file offset.
  static constexpr std::size_t kAlignment = kRawAlignment;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool direct_ = false;
  std::uint64_t frames_ = 0;
  std::uint64_t size_ = 0;  // bytes in the file
  std::uint64_t last_offset_ = 0;
  AlignedBytes header_;   // the record's header block
  AlignedBytes tail_;     // the last partial block of pixels, then zeros
  AlignedBytes staging_;  // pixels not aligned or strided, reused
  std::size_t staging_size_ = 0;
};

/// Reads pixels back from a container while it is still being written, at the offsets its
/// writer reported: capture's processing, when it falls behind the camera, takes frames
/// from the recording instead of holding on to camera buffers.
class RawPixelReader {
 public:
  /// Throws IoError when the file cannot be opened.
  explicit RawPixelReader(const std::filesystem::path& path);
  ~RawPixelReader();
  RawPixelReader(const RawPixelReader&) = delete;
  RawPixelReader& operator=(const RawPixelReader&) = delete;

  /// The `size` bytes at `offset` (a multiple of 4 KiB), valid until the next call; throws
  /// FormatError naming the file when they are not all there.
  const std::uint8_t* read(std::uint64_t offset, std::uint64_t size);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  AlignedBytes buffer_;
  std::size_t buffer_size_ = 0;
};

/// What one record of the container says about its frame.
struct RawRecord {
  std::uint64_t header_offset = 0;  ///< of the record (its header), from the start of the file
  std::uint64_t offset = 0;         ///< of the pixels, from the start of the file
  std::uint64_t payload_size = 0;   ///< width * height * bytes a pixel
  FrameInfo info;
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::Mono8;
  int bit_depth = 8;
};

/// Indexes a container on open. A damaged or partially written tail (a crash
/// while recording) ends the index there and is reported, never thrown.
class RawFrameReader {
 public:
  /// Throws IoError when the file cannot be opened, FormatError when it is not a container.
  explicit RawFrameReader(const std::filesystem::path& path);
  ~RawFrameReader();
  RawFrameReader(const RawFrameReader&) = delete;
  RawFrameReader& operator=(const RawFrameReader&) = delete;

  const std::vector<RawRecord>& records() const { return records_; }
  std::size_t size() const { return records_.size(); }
  /// Bytes after the last complete record (0 for a cleanly closed file).
  std::uint64_t trailing_bytes() const { return trailing_bytes_; }
  /// Copies frame k's pixels into `dst` (at least payload_size bytes). Thread-safe
  /// (pread). Throws FormatError naming the file when the read comes up short.
  void read_pixels(std::size_t k, std::uint8_t* dst) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<RawRecord> records_;
  std::uint64_t trailing_bytes_ = 0;
};

}  // namespace omniprof
