// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/aravis/aravis_source.hpp"

#include <arv.h>
#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <memory>
#include <thread>

#include "frame_indexer.hpp"
#include "genicam.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/raw_frames.hpp"
#include "omniprof/io/sensor_file.hpp"
#include "pixel_unpack.hpp"

namespace omniprof {
namespace {

// PFNC codes Aravis 0.8 has no names for.
constexpr ArvPixelFormat kMono10p = 0x010A0046u;
constexpr ArvPixelFormat kMono12p = 0x010C0047u;

std::int64_t realtime_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

std::optional<PackedLayout> packed_layout(ArvPixelFormat f) {
  if (f == ARV_PIXEL_FORMAT_MONO_10_PACKED) return PackedLayout::Mono10Packed;
  if (f == ARV_PIXEL_FORMAT_MONO_12_PACKED) return PackedLayout::Mono12Packed;
  if (f == kMono10p) return PackedLayout::Mono10p;
  if (f == kMono12p) return PackedLayout::Mono12p;
  return std::nullopt;
}

/// Significant bits of an unpacked grey format, 0 when it is not one we take.
int unpacked_depth(ArvPixelFormat f) {
  if (f == ARV_PIXEL_FORMAT_MONO_8) return 8;
  if (f == ARV_PIXEL_FORMAT_MONO_10) return 10;
  if (f == ARV_PIXEL_FORMAT_MONO_12) return 12;
  if (f == ARV_PIXEL_FORMAT_MONO_14) return 14;
  if (f == ARV_PIXEL_FORMAT_MONO_16) return 16;
  return 0;
}

/// A stream buffer's memory and the connection it belongs to. The memory is the raw
/// recorder's aligned kind, so frames.raw takes it without a copy (O_DIRECT).
struct PoolBuffer {
  std::uint64_t generation;
  AlignedBytes memory;
};

ArvBuffer* new_pool_buffer(std::size_t payload, std::uint64_t generation) {
  auto tag = std::make_unique<PoolBuffer>(PoolBuffer{generation, allocate_aligned(payload)});
  void* memory = tag->memory.get();
  return arv_buffer_new_full(
      payload, memory, tag.release(), +[](gpointer data) { delete static_cast<PoolBuffer*>(data); });
}

std::uint64_t generation_of(ArvBuffer* b) {
  return static_cast<const PoolBuffer*>(arv_buffer_get_user_data(b))->generation;
}

// The user output's value goes first, so the line never shows a stale level when its
// source switches over to it.
void apply_line_drive(ArvCamera* cam, const OutputLineDrive& d) {
  genicam::set_enum(cam, "LineSelector", d.line);
  // Dedicated output lines often report LineMode=Output read-only: write it only when it differs.
  if (genicam::available(cam, "LineMode") && genicam::get_string(cam, "LineMode") != "Output") {
    genicam::set_enum(cam, "LineMode", "Output");
  }
  if (!d.user_output.empty()) {
    genicam::set_enum(cam, "UserOutputSelector", d.user_output);
    genicam::set_bool(cam, "UserOutputValue", d.user_value);
  }
  genicam::set_enum(cam, "LineSource", d.source);
}

std::string feature_text(ArvCamera* cam, const char* (*get)(ArvCamera*, GError**)) {
  genicam::ErrorSlot err;
  const char* v = get(cam, err.out());
  return v != nullptr && !err.failed() ? v : "";
}

// Adds the stream's own counts (buffers lost for want of a free one, GigE packets never
// received) to `c`.
void add_stream_statistics(ArvStream* stream, SourceCounters& c) {
  guint64 completed = 0;
  guint64 failures = 0;
  guint64 underruns = 0;
  arv_stream_get_statistics(stream, &completed, &failures, &underruns);
  c.underruns += underruns;
  if (ARV_IS_GV_STREAM(stream)) {
    guint64 resent = 0;
    guint64 missing = 0;
    arv_gv_stream_get_statistics(ARV_GV_STREAM(stream), &resent, &missing);
    c.missing_packets += missing;
  }
}

}  // namespace

struct AravisSource::Device {
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  ArvDevice* device = nullptr;  // owned by camera
  gulong lost_handler = 0;
  std::size_t payload = 0;
  ArvPixelFormat pixel_format = 0;

  Device() = default;
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;
  ~Device() {
    if (lost_handler != 0 && device != nullptr) g_signal_handler_disconnect(device, lost_handler);
    if (stream != nullptr) g_object_unref(stream);
    if (camera != nullptr) g_object_unref(camera);
  }
};

/// Mono16 buffers for frames unpacked from a packed format, reused frame after frame.
class AravisSource::UnpackPool final : public FrameBufferOwner {
 public:
  UnpackPool(std::size_t count, std::size_t pixels) : buffers_(count, std::vector<std::uint16_t>(pixels)) {
    for (std::size_t i = 0; i < count; ++i) free_.push_back(i);
  }
  std::size_t pixels() const { return buffers_.front().size(); }
  /// A free buffer's slot, or nullopt when every one is held by a frame.
  std::optional<std::size_t> acquire() {
    const std::lock_guard lock(mutex_);
    if (free_.empty()) return std::nullopt;
    const std::size_t slot = free_.back();
    free_.pop_back();
    return slot;
  }
  std::uint16_t* data(std::size_t slot) { return buffers_[slot].data(); }
  void release(void* buffer) noexcept override {
    const std::lock_guard lock(mutex_);
    free_.push_back(reinterpret_cast<std::uintptr_t>(buffer));
  }
  bool all_free() const {
    const std::lock_guard lock(mutex_);
    return free_.size() == buffers_.size();
  }

 private:
  std::vector<std::vector<std::uint16_t>> buffers_;
  std::vector<std::size_t> free_;
  mutable std::mutex mutex_;
};

AravisSource::AravisSource(AravisConfig config)
    : requested_(std::move(config)), indexer_(std::make_unique<FrameIndexer>(requested_.buffer_count)) {
  connect();
  if (requested_.sensor_file) {
    sensor_ = load_sensor_config(*requested_.sensor_file);
    if (sensor_.camera.width != applied_.width || sensor_.camera.height != applied_.height) {
      throw ConfigError(
          "camera.width",
          fmt::format("the sensor file {} describes {} x {} images but the camera delivers {} x {}",
                      requested_.sensor_file->string(), sensor_.camera.width, sensor_.camera.height,
                      applied_.width, applied_.height));
    }
  } else {
    sensor_ = default_sensor_config(applied_.width, applied_.height);
  }
}

AravisSource::~AravisSource() {
  stop();
  disconnect();
}

namespace {

using Device = AravisSource::Device;

std::unique_ptr<Device> open_device(const std::string& id) {
  auto dev = std::make_unique<Device>();
  genicam::ErrorSlot err;
  dev->camera = arv_camera_new(id.c_str(), err.out());
  if (dev->camera == nullptr || err.failed()) {
    throw DeviceError(
        fmt::format("cannot open camera '{}': {}", id, err.failed() ? err.message() : "no such device"));
  }
  dev->device = arv_camera_get_device(dev->camera);
  return dev;
}

// Trigger first: some cameras lock ROI and format while a trigger mode is being changed.
void apply_trigger(ArvCamera* cam, const AravisConfig& r, AravisConfig& a) {
  if (genicam::available(cam, "TriggerSelector")) genicam::set_enum(cam, "TriggerSelector", "FrameStart");
  if (r.trigger == TriggerMode::FreeRun) {
    if (genicam::available(cam, "TriggerMode")) genicam::set_enum(cam, "TriggerMode", "Off");
    return;
  }
  genicam::set_enum(cam, "TriggerMode", "On");
  if (r.trigger == TriggerMode::Software) {
    a.trigger_source = genicam::set_enum(cam, "TriggerSource", "Software");
    genicam::require(cam, "TriggerSoftware");
  } else {
    a.trigger_source = genicam::set_enum(cam, "TriggerSource", r.trigger_source);
    a.trigger_activation = genicam::set_enum(cam, "TriggerActivation", r.trigger_activation);
  }
}

void apply_format_and_roi(ArvCamera* cam, const AravisConfig& r, AravisConfig& a) {
  a.pixel_format = genicam::set_enum(cam, "PixelFormat", r.pixel_format);
  // Offsets to zero first so that any width up to the sensor's is accepted, then the ROI.
  if (genicam::available(cam, "OffsetX")) {
    if (genicam::get_int(cam, "OffsetX") != 0) genicam::set_int(cam, "OffsetX", 0);
    if (genicam::get_int(cam, "OffsetY") != 0) genicam::set_int(cam, "OffsetY", 0);
  } else if (r.offset_x.value_or(0) != 0 || r.offset_y.value_or(0) != 0) {
    genicam::require(cam, "OffsetX");
  }
  a.width = static_cast<int>(r.width > 0 ? genicam::set_int(cam, "Width", r.width)
                                         : genicam::get_int(cam, "Width"));
  a.height = static_cast<int>(r.height > 0 ? genicam::set_int(cam, "Height", r.height)
                                           : genicam::get_int(cam, "Height"));
  if (r.offset_x) a.offset_x = static_cast<int>(genicam::set_int(cam, "OffsetX", *r.offset_x));
  if (r.offset_y) a.offset_y = static_cast<int>(genicam::set_int(cam, "OffsetY", *r.offset_y));
}

void apply_exposure_settings(ArvCamera* cam, const AravisConfig& r, AravisConfig& a) {
  if (r.exposure_us) a.exposure_us = genicam::set_float(cam, genicam::kExposureTime, *r.exposure_us);
  if (r.gain) a.gain = genicam::set_float(cam, genicam::kGain, *r.gain);
  if (r.frame_rate && r.trigger == TriggerMode::FreeRun) {
    a.frame_rate = genicam::set_float(cam, genicam::kFrameRate, *r.frame_rate);
  }
  if (!r.strobe_line.empty()) {
    genicam::set_enum(cam, "LineSelector", r.strobe_line);
    genicam::set_enum(cam, "LineMode", "Output");
    genicam::set_enum(cam, "LineSource", "ExposureActive");
  }
  if (genicam::available(cam, "AcquisitionMode")) genicam::set_enum(cam, "AcquisitionMode", "Continuous");
}

// GigE Vision only: the packet socket and the packet size, checked against the read-back.
void apply_gv_transport(ArvCamera* cam, const AravisConfig& r, AravisConfig& a) {
  if (arv_camera_is_gv_device(cam) == FALSE) return;
  genicam::ErrorSlot err;
  if (!r.packet_socket) arv_camera_gv_set_stream_options(cam, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  if (r.packet_size > 0) {
    arv_camera_gv_set_packet_size(cam, r.packet_size, err.out());
  } else {
    arv_camera_gv_auto_packet_size(cam, err.out());
  }
  err.throw_if_failed("GevSCPSPacketSize");
  // The size is settled here; stop Aravis from renegotiating behind our back at stream creation.
  arv_camera_gv_set_packet_size_adjustment(cam, ARV_GV_PACKET_SIZE_ADJUSTMENT_NEVER);
  a.packet_size = static_cast<int>(arv_camera_gv_get_packet_size(cam, err.out()));
  err.throw_if_failed("GevSCPSPacketSize");
  if (r.packet_size > 0 && a.packet_size != r.packet_size) {
    throw ConfigError("GevSCPSPacketSize",
                      fmt::format("set to {} but the camera reports {}", r.packet_size, a.packet_size));
  }
}

void open_stream(Device& dev, const AravisConfig& r) {
  genicam::ErrorSlot err;
  dev.payload = arv_camera_get_payload(dev.camera, err.out());
  err.throw_if_failed("PayloadSize");
  dev.stream = arv_camera_create_stream(dev.camera, nullptr, nullptr, err.out());
  if (dev.stream == nullptr || err.failed()) {
    throw DeviceError(fmt::format("cannot open a stream from camera '{}': {}", r.device, err.message()));
  }
  if (!ARV_IS_GV_STREAM(dev.stream)) return;
  g_object_set(dev.stream, "packet-resend",
               r.packet_resend ? ARV_GV_STREAM_PACKET_RESEND_ALWAYS : ARV_GV_STREAM_PACKET_RESEND_NEVER,
               nullptr);
  if (r.socket_buffer > 0) {
    g_object_set(dev.stream, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size",
                 r.socket_buffer, nullptr);
  } else {
    g_object_set(dev.stream, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
  }
}

void read_pixel_format(Device& dev, const AravisConfig& a) {
  genicam::ErrorSlot err;
  dev.pixel_format = arv_camera_get_pixel_format(dev.camera, err.out());
  err.throw_if_failed("PixelFormat");
  if (unpacked_depth(dev.pixel_format) == 0 && !packed_layout(dev.pixel_format)) {
    throw ConfigError("PixelFormat", fmt::format("'{}' is not a grey format OmniProf reads", a.pixel_format));
  }
}

struct ExposureState {
  ExposureLimits limits;
  ExposureSetting now;
};

/// The camera's exposure and gain ranges and settings now.
ExposureState read_exposure(ArvCamera* cam, TriggerMode trigger) {
  ExposureLimits limits;
  ExposureSetting now;
  if (const auto e = genicam::read_float(cam, genicam::kExposureTime)) {
    limits.min_us = e->min;
    limits.max_us = e->max;
    now.exposure_us = e->value;
  }
  if (const auto g = genicam::read_float(cam, genicam::kGain)) {
    limits.min_gain_db = g->min;
    limits.max_gain_db = g->max;
    now.gain_db = g->value;
  }
  // Free-run: an exposure cannot outlast the frame period.
  if (trigger == TriggerMode::FreeRun) {
    if (const auto rate = genicam::read_float(cam, genicam::kFrameRate); rate && rate->value > 0) {
      limits.max_us = std::max(limits.min_us, std::min(limits.max_us, 1e6 / rate->value));
    }
  }
  return {limits, now};
}

}  // namespace

void AravisSource::connect() {
  const AravisConfig& r = requested_;
  std::unique_ptr<Device> dev = open_device(r.device);
  ArvCamera* cam = dev->camera;
  AravisConfig a = r;
  apply_trigger(cam, r, a);
  apply_format_and_roi(cam, r, a);
  apply_exposure_settings(cam, r, a);
  apply_gv_transport(cam, r, a);
  const ExposureState exposure = read_exposure(cam, r.trigger);
  exposure_limits_ = exposure.limits;
  exposure_label_ = {0, 0, exposure.now, exposure.now};
  open_stream(*dev, r);
  read_pixel_format(*dev, a);
  const std::size_t pixels = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
  if (packed_layout(dev->pixel_format) && (!unpack_ || unpack_->pixels() != pixels)) {
    // Frames still holding the old pool keep it alive only if it is not replaced: keep it then.
    if (!unpack_ || unpack_->all_free()) {
      unpack_ = std::make_unique<UnpackPool>(static_cast<std::size_t>(r.buffer_count), pixels);
    }
  }
  publish(std::move(dev), a);
}

ExposureLimits AravisSource::exposure_limits() const { return exposure_limits_; }

ExposureSetting AravisSource::apply_exposure(const ExposureSetting& wanted) {
  const ExposureLimits& l = exposure_limits_;
  ExposureSetting accepted{std::clamp(wanted.exposure_us, l.min_us, l.max_us),
                           std::clamp(wanted.gain_db, l.min_gain_db, l.max_gain_db)};
  const ExposureSetting old = exposure_label_.now;
  {
    const std::lock_guard control(control_mutex_);
    if (device_) {
      ArvCamera* cam = device_->camera;
      accepted.exposure_us = genicam::set_float(cam, genicam::kExposureTime, accepted.exposure_us);
      if (accepted.gain_db != old.gain_db)
        accepted.gain_db = genicam::set_float(cam, genicam::kGain, accepted.gain_db);
    }
    // A reconnection reapplies the latest setting.
    requested_.exposure_us = accepted.exposure_us;
    if (accepted.gain_db != old.gain_db || requested_.gain) requested_.gain = accepted.gain_db;
  }
  // The frame being exposed now arrives after the rest of its exposure, its readout and the
  // transport: allow the longer exposure and a margin for readout and a busy host.
  constexpr double kTransportMarginUs = 25'000;
  const double settle_us = std::max(old.exposure_us, accepted.exposure_us) + kTransportMarginUs;
  const std::int64_t now_ns = monotonic_now_ns();
  exposure_label_ = {now_ns, now_ns + static_cast<std::int64_t>(settle_us * 1e3), accepted, old};
  return accepted;
}

void AravisSource::publish(std::unique_ptr<Device> dev, const AravisConfig& applied) {
  // The remembered line drives are reapplied and the connection published in one step, so a
  // drive from another thread lands either before (and is reapplied) or on the new connection.
  const std::lock_guard control(control_mutex_);
  for (const OutputLineDrive& d : line_drives_) apply_line_drive(dev->camera, d);
  {
    const std::lock_guard lock(mutex_);
    ++generation_;
    for (int i = 0; i < requested_.buffer_count; ++i) {
      arv_stream_push_buffer(dev->stream, new_pool_buffer(dev->payload, generation_));
    }
    dev->lost_handler = g_signal_connect(
        dev->device, "control-lost",
        G_CALLBACK(+[](ArvDevice*, gpointer self) { static_cast<AravisSource*>(self)->lost_.store(true); }),
        this);
    device_ = std::move(dev);
  }
  applied_ = applied;
  lost_.store(false);
  first_after_connect_ = true;
  indexer_->reconnect();
}

void AravisSource::disconnect() noexcept {
  std::unique_ptr<Device> old;
  {
    const std::lock_guard control(control_mutex_);
    const std::lock_guard lock(mutex_);
    old = std::move(device_);
  }
  if (!old) return;
  if (!lost_.load()) arv_camera_stop_acquisition(old->camera, nullptr);
  add_stream_statistics(old->stream, closed_);
}

void AravisSource::start() {
  const std::lock_guard control(control_mutex_);
  if (started_ || !device_) return;
  genicam::ErrorSlot err;
  arv_camera_start_acquisition(device_->camera, err.out());
  err.throw_if_failed("AcquisitionStart");
  started_ = true;
  next_trigger_ns_ = monotonic_now_ns();
}

void AravisSource::stop() noexcept {
  const std::lock_guard control(control_mutex_);
  if (!started_) return;
  started_ = false;
  if (device_ && !lost_.load()) arv_camera_stop_acquisition(device_->camera, nullptr);
}

void AravisSource::software_trigger() {
  const std::lock_guard control(control_mutex_);
  if (!device_) throw DeviceLostError(fmt::format("camera '{}' is not connected", requested_.device));
  genicam::execute(device_->camera, "TriggerSoftware");
}

void AravisSource::release(void* buffer) noexcept {
  auto* b = static_cast<ArvBuffer*>(buffer);
  const std::lock_guard lock(mutex_);
  if (device_ && generation_of(b) == generation_) {
    arv_stream_push_buffer(device_->stream, b);
  } else {
    g_object_unref(b);  // a buffer of a connection that no longer exists
  }
}

void AravisSource::drive_output_line(const OutputLineDrive& drive) {
  const std::lock_guard control(control_mutex_);
  const auto it = std::find_if(line_drives_.begin(), line_drives_.end(),
                               [&](const OutputLineDrive& d) { return d.line == drive.line; });
  if (it != line_drives_.end()) {
    *it = drive;
  } else {
    line_drives_.push_back(drive);
  }
  if (!device_) throw DeviceLostError(fmt::format("camera '{}' is not connected", requested_.device));
  apply_line_drive(device_->camera, drive);
}

OutputLineDrive AravisSource::read_output_line(const std::string& line, const std::string& user_output) {
  const std::lock_guard control(control_mutex_);
  if (!device_) throw DeviceLostError(fmt::format("camera '{}' is not connected", requested_.device));
  ArvCamera* cam = device_->camera;
  OutputLineDrive d;
  d.line = genicam::set_enum(cam, "LineSelector", line);
  d.source = genicam::get_string(cam, "LineSource");
  if (!user_output.empty()) {
    d.user_output = genicam::set_enum(cam, "UserOutputSelector", user_output);
    d.user_value = genicam::get_bool(cam, "UserOutputValue");
  }
  return d;
}

std::vector<std::string> AravisSource::line_sources(const std::string& line) {
  const std::lock_guard control(control_mutex_);
  if (!device_) throw DeviceLostError(fmt::format("camera '{}' is not connected", requested_.device));
  genicam::set_enum(device_->camera, "LineSelector", line);
  return genicam::enum_entries(device_->camera, "LineSource");
}

CameraIdentity AravisSource::identity() {
  const std::lock_guard control(control_mutex_);
  if (!device_) throw DeviceLostError(fmt::format("camera '{}' is not connected", requested_.device));
  ArvCamera* cam = device_->camera;
  CameraIdentity id;
  id.vendor = feature_text(cam, arv_camera_get_vendor_name);
  id.model = feature_text(cam, arv_camera_get_model_name);
  id.serial = feature_text(cam, arv_camera_get_device_serial_number);
  if (id.serial.empty()) id.serial = feature_text(cam, arv_camera_get_device_id);
  if (genicam::available(cam, "DeviceFirmwareVersion"))
    id.firmware = genicam::get_string(cam, "DeviceFirmwareVersion");
  return id;
}

namespace {

/// The value now; nothing when the camera fails to say (a report never throws).
std::optional<double> value_now(ArvCamera* cam, const genicam::CameraFloat& f) {
  genicam::ErrorSlot err;
  if (f.available(cam, err.out()) == FALSE || err.failed()) return std::nullopt;
  const double v = f.get(cam, err.out());
  return err.failed() ? std::nullopt : std::optional<double>(v);
}

}  // namespace

CameraState AravisSource::camera_state() const {
  const std::lock_guard control(control_mutex_);
  CameraState state;
  if (!device_ || lost_.load()) return state;
  ArvCamera* cam = device_->camera;
  state.exposure_us = value_now(cam, genicam::kExposureTime);
  state.gain = value_now(cam, genicam::kGain);
  if (genicam::available(cam, "DeviceTemperature")) {
    genicam::ErrorSlot err;
    const double t = arv_camera_get_float(cam, "DeviceTemperature", err.out());
    if (!err.failed()) state.temperature_c = t;
  }
  return state;
}

FetchResult AravisSource::handle_loss(std::chrono::milliseconds timeout) {
  const std::int64_t now = monotonic_now_ns();
  if (device_) {
    gaps_.push_back(SourceGap{now, 0, indexer_->last_index(), 0});
    disconnect();
    backoff_ = requested_.reconnect_min;
    next_reconnect_ns_ = now + std::chrono::nanoseconds(backoff_).count();
    return {FetchStatus::Lost, {}};
  }
  if (now < next_reconnect_ns_) {
    const auto wait =
        std::min<std::int64_t>(next_reconnect_ns_ - now, std::chrono::nanoseconds(timeout).count());
    std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
    return {FetchStatus::Lost, {}};
  }
  try {
    connect();
    if (started_) {
      started_ = false;
      start();
    }
    ++counters_.reconnects;
  } catch (const Error&) {
    disconnect();
    backoff_ = std::min(backoff_ * 2, requested_.reconnect_max);
    next_reconnect_ns_ = monotonic_now_ns() + std::chrono::nanoseconds(backoff_).count();
    return {FetchStatus::Lost, {}};
  }
  return {FetchStatus::Timeout, {}};
}

FetchResult AravisSource::next(std::chrono::milliseconds timeout) {
  if (lost_.load() || !device_) return handle_loss(timeout);
  const std::int64_t deadline = monotonic_now_ns() + std::chrono::nanoseconds(timeout).count();
  const bool self_trigger = requested_.trigger == TriggerMode::Software && requested_.frame_rate && started_;
  const auto period = self_trigger ? static_cast<std::int64_t>(1e9 / *requested_.frame_rate) : 0;
  for (;;) {
    std::int64_t now = monotonic_now_ns();
    if (self_trigger && now >= next_trigger_ns_) {
      try {
        software_trigger();
      } catch (const DeviceError&) {
        lost_.store(true);
        return handle_loss(timeout);
      }
      next_trigger_ns_ += period;
      if (next_trigger_ns_ < now) next_trigger_ns_ = now + period;  // fell behind: do not burst
    }
    std::int64_t until = deadline;
    if (self_trigger) until = std::min(until, next_trigger_ns_);
    const auto wait_us = static_cast<guint64>(std::max<std::int64_t>(0, (until - now) / 1000));
    ArvBuffer* b = arv_stream_timeout_pop_buffer(device_->stream, wait_us);
    if (b != nullptr) {
      FetchResult r = deliver(b);
      if (r.status == FetchStatus::Frame) return r;
    }
    if (lost_.load()) return handle_loss(timeout);
    now = monotonic_now_ns();
    if (now >= deadline) return {FetchStatus::Timeout, {}};
  }
}

FetchResult AravisSource::deliver(void* arv_buffer) {
  auto* b = static_cast<ArvBuffer*>(arv_buffer);
  const std::int64_t mono = monotonic_now_ns();
  const std::int64_t real = realtime_now_ns();

  // Index: the device's frame id, unwrapped, continuing the previous connection's numbering
  // after a reconnect.
  const FrameIndexer::Step step = indexer_->next(arv_buffer_get_frame_id(b));
  const std::uint64_t index = step.index;
  if (step.dropped > 0) counters_.dropped += static_cast<std::uint64_t>(step.dropped);
  if (step.dropped < 0 && counters_.dropped > 0) --counters_.dropped;
  if (first_after_connect_) {
    if (!gaps_.empty() && gaps_.back().resumed_host_ns == 0) {
      gaps_.back().resumed_host_ns = mono;
      gaps_.back().next_index = index;
    }
    first_after_connect_ = false;
  }

  FrameInfo info;
  info.index = index;
  info.device_timestamp_ns = static_cast<std::int64_t>(arv_buffer_get_timestamp(b));
  // Aravis stamps arrival with the wall clock; move that instant onto CLOCK_MONOTONIC.
  const auto sys = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(b));
  info.host_timestamp_ns = sys > 0 && sys <= real ? mono - (real - sys) : mono;
  info.status =
      arv_buffer_get_status(b) == ARV_BUFFER_STATUS_SUCCESS ? FrameStatus::Ok : FrameStatus::Incomplete;
  const ExposureLabel& l = exposure_label_;
  const ExposureSetting taken = info.host_timestamp_ns < l.changed_ns    ? l.before
                                : info.host_timestamp_ns >= l.settled_ns ? l.now
                                                                         : ExposureSetting{};
  info.exposure_us = taken.exposure_us;
  info.gain_db = taken.gain_db;

  // Aravis gives the geometry of complete frames only; an incomplete one (perhaps without
  // its leader packet) has the connection's, which is fixed while it streams.
  const bool has_image = info.status == FrameStatus::Ok &&
                         arv_buffer_get_payload_type(b) == ARV_BUFFER_PAYLOAD_TYPE_IMAGE &&
                         arv_buffer_get_n_parts(b) > 0 &&
                         arv_buffer_get_part_data_type(b, 0) == ARV_BUFFER_PART_DATA_TYPE_2D_IMAGE;
  const ArvPixelFormat format = has_image ? arv_buffer_get_image_pixel_format(b) : device_->pixel_format;
  const int width = has_image ? arv_buffer_get_image_width(b) : applied_.width;
  const int height = has_image ? arv_buffer_get_image_height(b) : applied_.height;
  if (!has_image) info.status = FrameStatus::Incomplete;
  // The received size of an incomplete frame is short; the buffer itself always holds a full payload.
  const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_data(b, nullptr));
  const std::size_t pixels =
      static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0));
  const auto layout = packed_layout(format);
  const int depth = unpacked_depth(format);
  const std::size_t need = layout ? packed_size(*layout, pixels) : pixels * (depth > 8 ? 2 : 1);
  if (data == nullptr || pixels == 0 || (depth == 0 && !layout) || need > device_->payload) {
    ++counters_.dropped;
    release(b);
    return {FetchStatus::Timeout, {}};
  }
  (info.status == FrameStatus::Ok ? counters_.completed : counters_.incomplete) += 1;

  if (layout) {
    const auto slot = unpack_ ? unpack_->acquire() : std::nullopt;
    if (!slot || unpack_->pixels() != pixels) {
      ++counters_.underruns;
      if (slot) unpack_->release(reinterpret_cast<void*>(*slot));
      release(b);
      return {FetchStatus::Timeout, {}};
    }
    std::uint16_t* out = unpack_->data(*slot);
    unpack_mono(*layout, data, pixels, out);
    release(b);
    const FrameView view{reinterpret_cast<const std::uint8_t*>(out),
                         width,
                         height,
                         static_cast<std::ptrdiff_t>(width) * 2,
                         PixelFormat::Mono16,
                         packed_bit_depth(*layout)};
    return {FetchStatus::Frame, Frame(view, info, unpack_.get(), reinterpret_cast<void*>(*slot))};
  }
  const FrameView view{data,
                       width,
                       height,
                       static_cast<std::ptrdiff_t>(width) * (depth > 8 ? 2 : 1),
                       depth > 8 ? PixelFormat::Mono16 : PixelFormat::Mono8,
                       depth};
  return {FetchStatus::Frame, Frame(view, info, this, b)};
}

SourceCounters AravisSource::counters() const {
  SourceCounters c = counters_;
  c.underruns += closed_.underruns;
  c.missing_packets += closed_.missing_packets;
  const std::lock_guard lock(mutex_);
  if (device_) add_stream_statistics(device_->stream, c);
  return c;
}

std::vector<SourceGap> AravisSource::gaps() const { return gaps_; }

std::string AravisSource::describe() const { return "aravis:" + requested_.device; }

void register_aravis_source() {
  static const bool registered =
      register_source_scheme("aravis", [](const std::string& rest, const SourceOptions& o) {
        return std::unique_ptr<FrameSource>(new AravisSource(aravis_config_from_options(rest, o)));
      });
  (void)registered;
}

}  // namespace omniprof
