#pragma once
// The raw frame container `frames.raw` (docs/formats.md): a 4 KiB file header,
// then one record a frame, each a 64-byte header, the packed pixels and padding to
// the next 4 KiB boundary. Sequential, large writes keep up with the camera.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "omniprof/frame.hpp"

namespace omniprof {

/// Appends frames to a container. Each record is complete on disk (as far as the
/// kernel is concerned) before write() returns; a crash can only cut the last one.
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

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t frames_ = 0;
  std::vector<std::uint8_t> staging_;  // header + rows of a strided view, reused
};

/// What one record of the container says about its frame.
struct RawRecord {
  std::uint64_t offset = 0;        ///< of the pixels, from the start of the file
  std::uint64_t payload_size = 0;  ///< width * height * bytes a pixel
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
