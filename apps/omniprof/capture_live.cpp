// SPDX-License-Identifier: BSD-3-Clause
#include "capture_live.hpp"

#include <fmt/format.h>

#include "omniprof/live/live_assets.hpp"

namespace omniprof::cli {
namespace {

LiveServerOptions server_options(const std::string& listen) {
  LiveServerOptions o;
  o.listen = parse_listen_address(listen, "--serve");
  o.assets = default_live_assets();
  return o;
}

}  // namespace

CaptureLive::CaptureLive(const std::string& listen, const SensorConfig& sensor)
    : server_(server_options(listen)), publisher_(server_, sensor) {}

std::string CaptureLive::url() const {
  const ListenAddress a = server_.local_address();
  return fmt::format("http://{}:{}/", a.address, a.port);
}

void CaptureLive::attach(CaptureOptions& o) {
  output_ = o.output;
  o.profile_ready = [this](const FrameView& view, const Profile& p,
                           const std::optional<Eigen::Isometry3d>& pose) {
    publisher_.publish_frame(view, p, pose);
  };
}

void CaptureLive::status(const InstrumentHealth& h) {
  const CaptureStats& s = h.capture;
  const double dt = s.elapsed_s - last_.elapsed_s;
  LiveStatus st;
  st.fps = dt > 0 ? static_cast<double>(s.frames - last_.frames) / dt : 0;
  st.frames = s.frames;
  st.dropped = s.source.dropped;
  st.incomplete = s.incomplete;
  st.queue_depth = s.frames - s.profiles;
  if (h.laser) st.laser = h.laser->on ? "on" : "off";
  st.camera_lost = !s.gaps.empty() && s.gaps.back().resumed_host_ns == 0;
  st.odometry_lost = s.unposed > last_.unposed || (h.odometry && !h.odometry->feed.connected);
  if (h.odometry && h.odometry->feed.last_receive_ns) {
    st.odometry_lag_s = static_cast<double>(h.odometry->at_ns - *h.odometry->feed.last_receive_ns) / 1e9;
  }
  st.exposure_us = h.camera.exposure_us;
  st.camera_temperature_c = h.camera.temperature_c;
  st.disk_mb_s = dt > 0 ? static_cast<double>(s.bytes - last_.bytes) / dt / 1e6 : 0;
  std::error_code ec;
  const auto space = std::filesystem::space(output_, ec);
  if (!ec) st.disk_free_gb = static_cast<double>(space.available) / 1e9;
  publisher_.publish_status(st);
  last_ = s;
}

}  // namespace omniprof::cli
