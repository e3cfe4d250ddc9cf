// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Camera frames: a non-owning view of pixels straight from a buffer, and a
// move-only Frame that returns its buffer to the source's pool when it dies.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "omniprof/core/clock.hpp"  // host_timestamp_ns is on monotonic_now_ns()

namespace omniprof {

enum class PixelFormat : std::uint8_t {
  Mono8,   ///< one byte a pixel
  Mono16,  ///< two bytes a pixel (little endian), `bit_depth` significant bits (10, 12 or 16)
};

/// A window onto pixel memory; never owns it.
struct FrameView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;  ///< bytes from one row to the next
  PixelFormat format = PixelFormat::Mono8;
  int bit_depth = 8;  ///< significant bits: 8, 10, 12 or 16

  int bytes_per_pixel() const { return format == PixelFormat::Mono8 ? 1 : 2; }
  int max_value() const { return (1 << bit_depth) - 1; }
  const std::uint8_t* row8(int v) const { return data + v * stride; }
  const std::uint16_t* row16(int v) const {
    return reinterpret_cast<const std::uint16_t*>(data + v * stride);
  }
  /// Pixel value at (u, v); no bounds check.
  int at(int u, int v) const { return format == PixelFormat::Mono8 ? row8(v)[u] : row16(v)[u]; }
};

/// Throws ConfigError when the view is inconsistent (null data, stride too small, bad depth).
void validate(const FrameView& view);

/// What happened to a frame on its way from the sensor.
enum class FrameStatus : std::uint8_t {
  Ok,          ///< complete
  Incomplete,  ///< delivered with missing data (for example lost packets)
};

struct FrameInfo {
  std::uint64_t index = 0;               ///< frame counter of the source (gaps mean drops)
  std::int64_t device_timestamp_ns = 0;  ///< the camera's own clock (or the dataset's time)
  std::int64_t host_timestamp_ns = 0;    ///< host CLOCK_MONOTONIC at arrival
  FrameStatus status = FrameStatus::Ok;
  double exposure_us = 0;  ///< exposure the frame was taken with, microseconds; 0: unknown
  double gain_db = 0;      ///< gain it was taken with, dB
};

/// Implemented by whatever owns frame buffers (a camera's pool, a source's ring).
class FrameBufferOwner {
 public:
  virtual void release(void* buffer) noexcept = 0;

 protected:
  ~FrameBufferOwner() = default;
};

/// A frame handed out by a source. Move-only; the pixels stay valid while it lives.
class Frame {
 public:
  Frame() = default;
  /// A frame whose pixels belong to `owner`, given back through `owner->release(buffer)`.
  Frame(FrameView view, FrameInfo info, FrameBufferOwner* owner, void* buffer)
      : view_(view), info_(info), owner_(owner), buffer_(buffer) {}
  /// A frame that owns its pixels (tests, one-off loads).
  Frame(std::vector<std::uint8_t> pixels, FrameView layout, FrameInfo info);
  Frame(Frame&& other) noexcept;
  Frame& operator=(Frame&& other) noexcept;
  Frame(const Frame&) = delete;
  Frame& operator=(const Frame&) = delete;
  ~Frame() { reset(); }

  const FrameView& view() const { return view_; }
  const FrameInfo& info() const { return info_; }
  FrameInfo& info() { return info_; }
  bool empty() const { return view_.data == nullptr; }
  /// Gives the buffer back now.
  void reset() noexcept;

 private:
  FrameView view_;
  FrameInfo info_;
  FrameBufferOwner* owner_ = nullptr;
  void* buffer_ = nullptr;
  std::vector<std::uint8_t> owned_;
};

}  // namespace omniprof
