// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/frame.hpp"

#include <string>
#include <utility>

#include "omniprof/core/errors.hpp"

namespace omniprof {

void validate(const FrameView& v) {
  if (v.data == nullptr) throw ConfigError("frame", "no pixel data");
  if (v.width <= 0 || v.height <= 0) {
    throw ConfigError("frame", "invalid size " + std::to_string(v.width) + " x " + std::to_string(v.height));
  }
  const bool mono8 = v.format == PixelFormat::Mono8;
  if (mono8 ? v.bit_depth != 8 : (v.bit_depth < 9 || v.bit_depth > 16)) {
    throw ConfigError("frame", "bit depth " + std::to_string(v.bit_depth) + " does not fit the pixel format");
  }
  if (v.stride < static_cast<std::ptrdiff_t>(v.width) * v.bytes_per_pixel()) {
    throw ConfigError("frame", "row stride " + std::to_string(v.stride) + " is shorter than a row");
  }
}

Frame::Frame(std::vector<std::uint8_t> pixels, FrameView layout, FrameInfo info)
    : view_(layout), info_(info), owned_(std::move(pixels)) {
  view_.data = owned_.data();
  if (owned_.size() < static_cast<std::size_t>(layout.stride) * static_cast<std::size_t>(layout.height)) {
    throw ConfigError("frame", "pixel buffer is smaller than stride x height");
  }
}

Frame::Frame(Frame&& other) noexcept
    : view_(other.view_),
      info_(other.info_),
      owner_(other.owner_),
      buffer_(other.buffer_),
      owned_(std::move(other.owned_)) {
  other.view_ = {};
  other.owner_ = nullptr;
  other.buffer_ = nullptr;
}

Frame& Frame::operator=(Frame&& other) noexcept {
  if (this != &other) {
    reset();
    view_ = other.view_;
    info_ = other.info_;
    owner_ = other.owner_;
    buffer_ = other.buffer_;
    owned_ = std::move(other.owned_);
    other.view_ = {};
    other.owner_ = nullptr;
    other.buffer_ = nullptr;
  }
  return *this;
}

void Frame::reset() noexcept {
  if (owner_ != nullptr) owner_->release(buffer_);
  owner_ = nullptr;
  buffer_ = nullptr;
  owned_.clear();
  view_ = {};
}

}  // namespace omniprof
