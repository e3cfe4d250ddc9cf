// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Test harness: Aravis's own GigE Vision fake camera, in this process, on 127.0.0.1,
// painting ground-truth frames (a laser ring whose radius steps with the frame id) in
// whatever pixel format the driver chose. Run only inside a private network namespace
// (tests/support/netns_run.sh).
#include <arv.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace omniprof::test {

inline const char* kFakeAddress = "127.0.0.1";
/// GVSP packet size for streaming whole frames over loopback. Not 8192: such a datagram is
/// charged 16 KiB against the receive buffer (rmem_max, 4 MiB here), so a 4 MB frame overflows
/// it and most frames lose packets; 60000-byte datagrams cost little more than their size.
inline constexpr int kLoopbackPacketSize = 60000;

/// The ground truth: 8-bit brightness of sensor pixel (x, y) in the frame with device id `frame_id`.
class RingPattern {
 public:
  static constexpr int kPeriod = 8;
  RingPattern(int sensor_width, int sensor_height)
      : cx_(0.5 * (sensor_width - 1)),
        cy_(0.5 * (sensor_height - 1)),
        r0_(0.1 * sensor_height),
        step_(0.3 * sensor_height / kPeriod) {
    for (int i = 0; i < kLut; ++i) {
      const double d = (i - kLut / 2) / 16.0;
      lut_[i] = static_cast<std::uint8_t>(std::lround(12.0 + 200.0 * std::exp(-d * d / (2 * 1.5 * 1.5))));
    }
  }
  double radius(std::uint64_t frame_id) const {
    return r0_ + static_cast<double>(frame_id % kPeriod) * step_;
  }
  int value8(int x, int y, std::uint64_t frame_id) const {
    const double d = std::hypot(x - cx_, y - cy_) - radius(frame_id);
    const long i = std::lround(d * 16.0) + kLut / 2;
    return i < 0 || i >= kLut ? 12 : lut_[static_cast<std::size_t>(i)];
  }
  double cx() const { return cx_; }
  double cy() const { return cy_; }

 private:
  static constexpr int kLut = 16 * 64;
  double cx_, cy_, r0_, step_;
  std::uint8_t lut_[kLut];
};

/// Bits per stored value and whether the format is one of the packed ones.
inline int significant_bits(ArvPixelFormat f) {
  switch (f) {
    case ARV_PIXEL_FORMAT_MONO_10:
    case ARV_PIXEL_FORMAT_MONO_10_PACKED:
    case 0x010A0046u:
      return 10;
    case ARV_PIXEL_FORMAT_MONO_12:
    case ARV_PIXEL_FORMAT_MONO_12_PACKED:
    case 0x010C0047u:
      return 12;
    case ARV_PIXEL_FORMAT_MONO_16:
      return 16;
    default:
      return 8;
  }
}

/// Writes `values` in pixel format `f`, bit by bit from the format definitions (an
/// implementation independent of the driver's unpacker).
inline void encode(ArvPixelFormat f, const std::vector<std::uint16_t>& values, std::uint8_t* out) {
  const std::size_t n = values.size();
  auto put_bit = [&](std::size_t pos, unsigned bit) {
    if (bit) out[pos / 8] = static_cast<std::uint8_t>(out[pos / 8] | (1u << (pos % 8)));
  };
  if (f == ARV_PIXEL_FORMAT_MONO_8) {
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>(values[i]);
  } else if (f == ARV_PIXEL_FORMAT_MONO_10 || f == ARV_PIXEL_FORMAT_MONO_12 ||
             f == ARV_PIXEL_FORMAT_MONO_16) {
    for (std::size_t i = 0; i < n; ++i) {
      out[2 * i] = static_cast<std::uint8_t>(values[i] & 0xFF);
      out[2 * i + 1] = static_cast<std::uint8_t>(values[i] >> 8);
    }
  } else if (f == 0x010A0046u || f == 0x010C0047u) {  // PFNC Mono10p / Mono12p: LSB-first bit stream
    const int bits = significant_bits(f);
    std::memset(out, 0, (n * static_cast<std::size_t>(bits) + 7) / 8);
    for (std::size_t i = 0; i < n; ++i)
      for (int b = 0; b < bits; ++b)
        put_bit(i * static_cast<std::size_t>(bits) + static_cast<std::size_t>(b), (values[i] >> b) & 1u);
  } else {  // GigE Vision Mono10Packed / Mono12Packed: byte 0 and 2 high bits, byte 1 low bits of both
    const int low = significant_bits(f) - 8;
    for (std::size_t i = 0; i < n; i += 2) {
      const unsigned a = values[i];
      const unsigned b = i + 1 < n ? values[i + 1] : 0;
      std::uint8_t* g = out + i / 2 * 3;
      g[0] = static_cast<std::uint8_t>(a >> low);
      g[1] = static_cast<std::uint8_t>((a & ((1u << low) - 1)) | ((b & ((1u << low) - 1)) << 4));
      g[2] = static_cast<std::uint8_t>(b >> low);
    }
  }
}

struct FakeCameraSetup {
  std::string genicam_xml;  ///< empty: the fake camera's own description
  int sensor_width = 2048;
  int sensor_height = 2048;
  double lost_ratio = 0.0;          ///< probability each GVSP packet is not sent
  double trigger_frequency = 25.0;  ///< how often the fake polls its software trigger, Hz
  /// Full-sensor Mono8 images shown in turn instead of the ring (virtual-sensor frames).
  std::vector<std::vector<std::uint8_t>> images;
  /// Called as each frame is painted, just before it is sent (the instant of "exposure").
  std::function<void(std::uint64_t frame_id)> on_paint;
};

class FakeGvCamera {
 public:
  explicit FakeGvCamera(FakeCameraSetup setup)
      : setup_(std::move(setup)), pattern_(setup_.sensor_width, setup_.sensor_height) {
    start();
  }
  ~FakeGvCamera() { stop(); }
  FakeGvCamera(const FakeGvCamera&) = delete;
  FakeGvCamera& operator=(const FakeGvCamera&) = delete;

  /// Powers the camera up (again): fresh registers, as after a real power cycle.
  void start() {
    if (gv_ != nullptr) return;
    gv_ = arv_gv_fake_camera_new_full(kFakeAddress, nullptr,
                                      setup_.genicam_xml.empty() ? nullptr : setup_.genicam_xml.c_str());
    if (gv_ == nullptr || arv_gv_fake_camera_is_running(gv_) == FALSE) {
      throw std::runtime_error(
          "the fake GigE camera could not bind 127.0.0.1:3956 (not in a network namespace?)");
    }
    g_object_set(gv_, "gvsp-lost-ratio", setup_.lost_ratio, nullptr);
    ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(gv_);
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH,
                                   static_cast<guint32>(setup_.sensor_width));
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT,
                                   static_cast<guint32>(setup_.sensor_height));
    arv_fake_camera_set_trigger_frequency(fake, setup_.trigger_frequency);
    arv_fake_camera_set_fill_pattern(fake, &FakeGvCamera::fill, this);
  }
  /// Powers it down: the control and stream sockets close, as when a cable is pulled.
  void stop() {
    if (gv_ != nullptr) g_object_unref(gv_);
    gv_ = nullptr;
  }
  void set_lost_ratio(double ratio) {
    setup_.lost_ratio = ratio;
    if (gv_ != nullptr) g_object_set(gv_, "gvsp-lost-ratio", ratio, nullptr);
  }
  std::uint32_t read_register(std::uint32_t address) const {
    guint32 v = 0;
    arv_fake_camera_read_register(arv_gv_fake_camera_get_fake_camera(gv_), address, &v);
    return v;
  }
  const RingPattern& pattern() const { return pattern_; }

 private:
  using Key = std::tuple<int, int, int, int, ArvPixelFormat, std::uint64_t>;

  static void fill(ArvBuffer* buffer, void* self, guint32, guint32, ArvPixelFormat format) {
    static_cast<FakeGvCamera*>(self)->paint(buffer, format);
  }
  // Frames repeat with the pattern period, so each distinct one is rendered once and copied after.
  void paint(ArvBuffer* buffer, ArvPixelFormat format) {
    const int w = arv_buffer_get_image_width(buffer);
    const int h = arv_buffer_get_image_height(buffer);
    const int x0 = arv_buffer_get_image_x(buffer);
    const int y0 = arv_buffer_get_image_y(buffer);
    const std::size_t payload = static_cast<std::size_t>(w) * h * ARV_PIXEL_FORMAT_BIT_PER_PIXEL(format) / 8;
    auto* out = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
    if (setup_.on_paint) setup_.on_paint(arv_buffer_get_frame_id(buffer));
    if (!setup_.images.empty()) {
      const bool fits =
          format == ARV_PIXEL_FORMAT_MONO_8 && w == setup_.sensor_width && h == setup_.sensor_height;
      if (fits)
        std::memcpy(out, setup_.images[arv_buffer_get_frame_id(buffer) % setup_.images.size()].data(),
                    payload);
      if (!fits) std::memset(out, 0, payload);
      return;
    }
    const std::uint64_t k = arv_buffer_get_frame_id(buffer) % RingPattern::kPeriod;
    const Key key{w, h, x0, y0, format, k};
    const std::lock_guard lock(mutex_);
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      if (cache_.size() > 4 * RingPattern::kPeriod) cache_.clear();
      const int shift = significant_bits(format) - 8;
      std::vector<std::uint16_t> values(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
          values[static_cast<std::size_t>(v) * w + u] =
              static_cast<std::uint16_t>(pattern_.value8(u + x0, v + y0, k) << shift);
      std::vector<std::uint8_t> bytes(values.size() * 2 + 8, 0);
      encode(format, values, bytes.data());
      it = cache_.emplace(key, std::move(bytes)).first;
    }
    std::memcpy(out, it->second.data(), payload);
  }

  FakeCameraSetup setup_;
  RingPattern pattern_;
  ArvGvFakeCamera* gv_ = nullptr;
  std::mutex mutex_;
  std::map<Key, std::vector<std::uint8_t>> cache_;
};

}  // namespace omniprof::test
