// SPDX-License-Identifier: BSD-3-Clause
// aravis_grab: the bare Aravis grab loop that `omniprof capture` is measured against
// (benchmarks/capture_speed.sh). It sets the camera and stream up as AravisSource does
// (Mono8 ROI, fixed GVSP packet size, packet socket choice, resend, automatic socket
// buffer, the same count of page-aligned buffers) and only pops and pushes buffers back:
// no recording, no extraction. Prints one JSON object.
//
//   aravis_grab ADDRESS --width W --height H --packet-size P --duration S
//               [--frame-rate HZ] [--buffers N] [--packet-socket 0|1]
#include <arv.h>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "omniprof/core/clock.hpp"

namespace {

using omniprof::monotonic_now_ns;

struct Options {
  std::string address;
  int width = 0;
  int height = 0;
  int packet_size = 1400;
  double duration_s = 10;
  double frame_rate = 0;
  int buffers = 16;
  bool packet_socket = false;
};

std::string status_name(ArvBufferStatus status) {
  switch (status) {
    case ARV_BUFFER_STATUS_MISSING_PACKETS:
      return "missing_packets";
    case ARV_BUFFER_STATUS_TIMEOUT:
      return "timeout";
    case ARV_BUFFER_STATUS_SIZE_MISMATCH:
      return "size_mismatch";
    case ARV_BUFFER_STATUS_FILLING:
      return "filling";
    case ARV_BUFFER_STATUS_ABORTED:
      return "aborted";
    case ARV_BUFFER_STATUS_WRONG_PACKET_ID:
      return "wrong_packet_id";
    default:
      return fmt::format("status_{}", static_cast<int>(status));
  }
}

[[noreturn]] void die(const std::string& what, GError* error) {
  std::fprintf(stderr, "aravis_grab: %s: %s\n", what.c_str(), error != nullptr ? error->message : "failed");
  std::exit(1);
}

Options parse(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s ADDRESS --width W --height H --packet-size P --duration S "
                 "[--frame-rate HZ] [--buffers N] [--packet-socket 0|1]\n",
                 argv[0]);
    std::exit(2);
  }
  Options o;
  o.address = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const char* value = argv[i + 1];
    if (key == "--width")
      o.width = std::atoi(value);
    else if (key == "--height")
      o.height = std::atoi(value);
    else if (key == "--packet-size")
      o.packet_size = std::atoi(value);
    else if (key == "--duration")
      o.duration_s = std::atof(value);
    else if (key == "--frame-rate")
      o.frame_rate = std::atof(value);
    else if (key == "--buffers")
      o.buffers = std::atoi(value);
    else if (key == "--packet-socket")
      o.packet_socket = std::atoi(value) != 0;
    else {
      std::fprintf(stderr, "aravis_grab: unknown option %s\n", key.c_str());
      std::exit(2);
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  GError* error = nullptr;
  ArvCamera* camera = arv_camera_new(o.address.c_str(), &error);
  if (camera == nullptr) die("cannot open " + o.address, error);
  arv_camera_set_pixel_format(camera, ARV_PIXEL_FORMAT_MONO_8, &error);
  if (error == nullptr && o.width > 0) arv_camera_set_integer(camera, "Width", o.width, &error);
  if (error == nullptr && o.height > 0) arv_camera_set_integer(camera, "Height", o.height, &error);
  if (error == nullptr && o.frame_rate > 0) arv_camera_set_frame_rate(camera, o.frame_rate, &error);
  if (error == nullptr) arv_camera_set_acquisition_mode(camera, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
  if (error != nullptr) die("configuration", error);
  if (!o.packet_socket) arv_camera_gv_set_stream_options(camera, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  arv_camera_gv_set_packet_size(camera, o.packet_size, &error);
  if (error != nullptr) die("GevSCPSPacketSize", error);
  arv_camera_gv_set_packet_size_adjustment(camera, ARV_GV_PACKET_SIZE_ADJUSTMENT_NEVER);
  const guint payload = arv_camera_get_payload(camera, &error);
  if (error != nullptr) die("PayloadSize", error);
  ArvStream* stream = arv_camera_create_stream(camera, nullptr, nullptr, &error);
  if (stream == nullptr) die("stream", error);
  g_object_set(stream, "packet-resend", ARV_GV_STREAM_PACKET_RESEND_ALWAYS, "socket-buffer",
               ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
  // Page-aligned memory, as AravisSource allocates it (so the recorder can write it directly).
  std::vector<void*> memory;
  for (int i = 0; i < o.buffers; ++i) {
    memory.push_back(std::aligned_alloc(4096, (payload + 4095) / 4096 * 4096));
    arv_stream_push_buffer(stream, arv_buffer_new(payload, memory.back()));
  }

  arv_camera_start_acquisition(camera, &error);
  if (error != nullptr) die("AcquisitionStart", error);
  const std::int64_t began = monotonic_now_ns();
  const std::int64_t end = began + static_cast<std::int64_t>(o.duration_s * 1e9);
  std::uint64_t completed = 0;
  std::uint64_t failed = 0;
  std::map<std::string, std::uint64_t> failures;  // by ArvBufferStatus
  std::int64_t first_ns = 0;
  std::int64_t last_ns = 0;
  while (monotonic_now_ns() < end) {
    ArvBuffer* buffer = arv_stream_timeout_pop_buffer(stream, 100000);
    if (buffer == nullptr) continue;
    if (arv_buffer_get_status(buffer) == ARV_BUFFER_STATUS_SUCCESS) {
      // When the stream completed the frame, the instant capture records too (not when it is
      // popped here: the first pop comes late and would shorten the span).
      last_ns = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(buffer));
      if (completed++ == 0) first_ns = last_ns;
    } else {
      ++failed;
      ++failures[status_name(arv_buffer_get_status(buffer))];
    }
    arv_stream_push_buffer(stream, buffer);
  }
  arv_camera_stop_acquisition(camera, nullptr);
  guint64 n_completed = 0;
  guint64 n_failures = 0;
  guint64 n_underruns = 0;
  arv_stream_get_statistics(stream, &n_completed, &n_failures, &n_underruns);
  guint64 resent = 0;
  guint64 missing = 0;
  arv_gv_stream_get_statistics(ARV_GV_STREAM(stream), &resent, &missing);
  const double span_s = static_cast<double>(last_ns - first_ns) * 1e-9;
  std::string by_status;
  for (const auto& [name, n] : failures)
    by_status += fmt::format("{}\"{}\": {}", by_status.empty() ? "" : ", ", name, n);
  fmt::print(
      "{{\"completed\": {}, \"failed\": {}, \"failures\": {{{}}}, \"underruns\": {}, \"missing_packets\": "
      "{}, "
      "\"resent_packets\": {}, \"fps\": {:.3f}, \"duration_s\": {:.3f}}}\n",
      completed, failed, by_status, n_underruns, missing, resent,
      completed > 1 && span_s > 0 ? static_cast<double>(completed - 1) / span_s : 0.0, o.duration_s);
  g_object_unref(stream);
  g_object_unref(camera);
  for (void* m : memory) std::free(m);
  return 0;
}
