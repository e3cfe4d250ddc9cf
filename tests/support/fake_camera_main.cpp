// SPDX-License-Identifier: BSD-3-Clause
// omniprof_fake_camera: Aravis's GigE Vision fake camera on 127.0.0.1 showing virtual-sensor
// frames, for CLI tests and speed measurements. Run it only inside a private network namespace
// (support/netns_run.sh). Prints "ready WIDTH HEIGHT" once it listens; SIGTERM/SIGINT end it.
//
//   omniprof_fake_camera SCENE [--frames N] [--config SIMULATION_JSON] [--xml GENICAM] [--lost-ratio R]
//                        [--truth FILE] [--exposure-reference US]
// With --exposure-reference the frames are as rendered at that exposure and scale with the
// exposure the client sets (ExposureTime, handed to the fill callback), clipping at 255.
#include <arv.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct Frames {
  int width = 0;
  int height = 0;
  std::vector<std::vector<std::uint8_t>> images;  // Mono8, one per simulated frame
  double reference_us = 0;                        // 0: exposure does not matter
};

// Frames are shown in order of the fake's frame id; a request for another geometry or
// format (the driver's ROI) gets a black image rather than a wrong picture.
void fill(ArvBuffer* buffer, void* data, guint32 exposure_us, guint32, ArvPixelFormat format) {
  const auto* frames = static_cast<const Frames*>(data);
  auto* out = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
  const int w = arv_buffer_get_image_width(buffer);
  const int h = arv_buffer_get_image_height(buffer);
  const std::size_t bytes = static_cast<std::size_t>(w) * h * ARV_PIXEL_FORMAT_BIT_PER_PIXEL(format) / 8;
  if (format != ARV_PIXEL_FORMAT_MONO_8 || w != frames->width || h != frames->height) {
    std::memset(out, 0, bytes);
    return;
  }
  const auto k = arv_buffer_get_frame_id(buffer) % frames->images.size();
  const std::vector<std::uint8_t>& image = frames->images[k];
  if (frames->reference_us <= 0) {
    std::memcpy(out, image.data(), bytes);
    return;
  }
  const double scale = exposure_us / frames->reference_us;
  for (std::size_t i = 0; i < bytes; ++i)
    out[i] = static_cast<std::uint8_t>(std::min(255.0, image[i] * scale + 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(
        stderr,
        "usage: %s SCENE [--frames N] [--config JSON] [--xml GENICAM] [--lost-ratio R] [--truth FILE]\n",
        argv[0]);
    return 2;
  }
  std::string scene = argv[1];
  omniprof::SourceOptions options{{"frames", "1"}};
  std::string xml;
  std::string truth;
  double lost = 0;
  double reference_us = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--frames")
      options["frames"] = argv[i + 1];
    else if (key == "--config")
      options["config"] = argv[i + 1];
    else if (key == "--xml")
      xml = argv[i + 1];
    else if (key == "--lost-ratio")
      lost = std::stod(argv[i + 1]);
    else if (key == "--truth")
      truth = argv[i + 1];
    else if (key == "--exposure-reference")
      reference_us = std::stod(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  try {
    omniprof::VirtualSensor sensor(omniprof::simulation_config_from_options(scene, options));
    if (sensor.pixel_format() != omniprof::PixelFormat::Mono8)
      throw omniprof::ConfigError("bit_depth", "8 bits only");
    Frames frames;
    frames.width = sensor.sensor().camera.width;
    frames.height = sensor.sensor().camera.height;
    frames.reference_us = reference_us;
    for (std::size_t k = 0; k < sensor.frame_count(); ++k) {
      frames.images.emplace_back(static_cast<std::size_t>(frames.width) * frames.height);
      sensor.render(k, frames.images.back().data(), frames.width);
    }
    if (!truth.empty()) std::ofstream(truth) << sensor.truth_json();

    ArvGvFakeCamera* gv =
        arv_gv_fake_camera_new_full("127.0.0.1", nullptr, xml.empty() ? nullptr : xml.c_str());
    if (gv == nullptr || arv_gv_fake_camera_is_running(gv) == FALSE) {
      std::fprintf(stderr, "cannot listen on 127.0.0.1:3956\n");
      return 1;
    }
    g_object_set(gv, "gvsp-lost-ratio", lost, nullptr);
    ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(gv);
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH,
                                   static_cast<guint32>(frames.width));
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT,
                                   static_cast<guint32>(frames.height));
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, static_cast<guint32>(frames.width));
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_HEIGHT,
                                   static_cast<guint32>(frames.height));
    arv_fake_camera_set_fill_pattern(fake, fill, &frames);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    std::printf("ready %d %d\n", frames.width, frames.height);
    std::fflush(stdout);
    while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    g_object_unref(gv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omniprof_fake_camera: %s\n", e.what());
    return 1;
  }
  return 0;
}
