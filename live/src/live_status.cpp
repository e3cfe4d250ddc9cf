// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/live/live_status.hpp"

#include <nlohmann/json.hpp>

namespace omniprof {
namespace {

template <typename T>
nlohmann::json or_null(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

std::string to_json_text(const LiveStatus& s) {
  return nlohmann::json{{"source", s.source},
                        {"fps", s.fps},
                        {"frames", s.frames},
                        {"dropped", s.dropped},
                        {"incomplete", s.incomplete},
                        {"queue_depth", s.queue_depth},
                        {"rays_with_peak", s.rays_with_peak},
                        {"rays_in_fan", s.rays_in_fan},
                        {"saturated_share", s.saturated_share},
                        {"exposure_us", or_null(s.exposure_us)},
                        {"laser", s.laser},
                        {"camera_lost", s.camera_lost},
                        {"odometry_lost", s.odometry_lost},
                        {"odometry_lag_s", or_null(s.odometry_lag_s)},
                        {"disk_mb_s", or_null(s.disk_mb_s)},
                        {"disk_free_gb", or_null(s.disk_free_gb)},
                        {"camera_temperature_c", or_null(s.camera_temperature_c)},
                        {"cloud_points", s.cloud_points}}
      .dump();
}

const std::string& live_status_schema() {
  static const std::string schema = [] {
    const nlohmann::json count = {{"type", "integer"}, {"minimum", 0}};
    const nlohmann::json number = {{"type", "number"}};
    const nlohmann::json maybe = {{"type", {"number", "null"}}};
    const nlohmann::json flag = {{"type", "boolean"}};
    return nlohmann::json{{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                          {"title", "omniprof status"},
                          {"type", "object"},
                          {"properties",
                           {{"source", {{"type", "string"}}},
                            {"fps", number},
                            {"frames", count},
                            {"dropped", count},
                            {"incomplete", count},
                            {"queue_depth", count},
                            {"rays_with_peak", count},
                            {"rays_in_fan", count},
                            {"saturated_share", number},
                            {"exposure_us", maybe},
                            {"laser", {{"type", "string"}, {"enum", {"on", "off", "unknown"}}}},
                            {"camera_lost", flag},
                            {"odometry_lost", flag},
                            {"odometry_lag_s", maybe},
                            {"disk_mb_s", maybe},
                            {"disk_free_gb", maybe},
                            {"camera_temperature_c", maybe},
                            {"cloud_points", count}}}}
        .dump();
  }();
  return schema;
}

}  // namespace omniprof
