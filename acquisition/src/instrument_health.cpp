// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/acquisition/instrument_health.hpp"

#include <nlohmann/json.hpp>

#include "instrument_files.hpp"

namespace omniprof {
namespace {

template <class T>
nlohmann::json optional_json(const std::optional<T>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json laser_json(const LaserHealth& h) {
  nlohmann::json doc = {{"lasers", laser_devices_json(h.devices)},
                        {"on", h.on},
                        {"events", h.events},
                        {"off_confirmed", h.off_confirmed}};
  if (!h.error.empty()) doc["error"] = h.error;
  return doc;
}

nlohmann::json odometry_json(const OdometryFeedHealth& o) {
  const PoseFeedHealth& h = o.feed;
  nlohmann::json doc = {{"source", o.source},
                        {"connected", h.connected},
                        {"samples", h.samples},
                        {"matched", h.matched},
                        {"unmatched", h.unmatched},
                        {"gaps", h.gaps},
                        {"longest_gap_ms", static_cast<double>(h.longest_gap_ns) / 1e6},
                        {"duplicates", h.duplicates},
                        {"out_of_order", h.out_of_order},
                        {"invalid", h.invalid},
                        {"time_outliers", h.time_outliers},
                        {"malformed", h.malformed},
                        {"reconnects", h.reconnects},
                        {"sync_ms", static_cast<double>(h.sync_threshold_ns) / 1e6},
                        {"clock_offset_ns", optional_json(h.clock_offset_ns)}};
  doc["last_age_ms"] = h.last_receive_ns
                           ? nlohmann::json(static_cast<double>(o.at_ns - *h.last_receive_ns) / 1e6)
                           : nlohmann::json(nullptr);
  if (!h.last_error.empty()) doc["last_error"] = h.last_error;
  return doc;
}

nlohmann::json gaps_json(const std::vector<SourceGap>& gaps) {
  nlohmann::json out = nlohmann::json::array();
  for (const SourceGap& g : gaps) {
    out.push_back({{"lost_host_ns", g.lost_host_ns},
                   {"resumed_host_ns", g.resumed_host_ns},
                   {"last_index", g.last_index},
                   {"next_index", g.next_index}});
  }
  return out;
}

}  // namespace

double capture_fps(const CaptureStats& s) {
  return s.elapsed_s > 0 && s.frames > 1 ? static_cast<double>(s.frames - 1) / s.elapsed_s : 0;
}

std::string health_json(const InstrumentHealth& health) {
  const CaptureStats& s = health.capture;
  nlohmann::json doc = {{"frames", s.frames},
                        {"dropped", s.source.dropped},
                        {"incomplete", s.incomplete},
                        {"profiles", s.profiles},
                        {"points", s.points},
                        {"fps", capture_fps(s)},
                        {"elapsed_s", s.elapsed_s},
                        {"bytes", s.bytes},
                        {"completed", s.source.completed},
                        {"missing_packets", s.source.missing_packets},
                        {"underruns", s.source.underruns},
                        {"reconnects", s.source.reconnects},
                        {"unposed", s.unposed},
                        {"queue_high_water", s.queue_high_water},
                        {"spilled", s.spilled},
                        {"behind_high_water", s.behind_high_water},
                        {"gaps", gaps_json(s.gaps)},
                        {"exposure",
                         {{"exposure_us", s.exposure.exposure_us},
                          {"gain_db", s.exposure.gain_db},
                          {"searching", s.exposure_searching},
                          {"merged_profiles", s.merged}}},
                        {"stopped", s.stopped},
                        {"source", health.source},
                        {"output", health.output.string()}};
  doc["camera"] = {{"exposure_us", optional_json(health.camera.exposure_us)},
                   {"gain", optional_json(health.camera.gain)},
                   {"temperature_c", optional_json(health.camera.temperature_c)}};
  if (health.laser) doc["laser"] = laser_json(*health.laser);
  if (health.odometry) doc["odometry"] = odometry_json(*health.odometry);
  if (!s.error.empty()) doc["error"] = s.error;
  return doc.dump();
}

}  // namespace omniprof
