// SPDX-License-Identifier: BSD-3-Clause
#include "instrument_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/odometry.hpp"

namespace omniprof {
namespace {

// frame_poses.csv words (no blanks, unlike to_string()).
// frame_poses.csv spells the statuses as identifiers (docs/formats.md).
std::string status_word(MatchStatus s) {
  std::string word = to_string(s);
  std::replace(word.begin(), word.end(), ' ', '_');
  return word;
}

}  // namespace

nlohmann::json laser_devices_json(std::span<const LaserDevice> devices) {
  nlohmann::json lasers = nlohmann::json::array();
  for (const LaserDevice& d : devices) {
    lasers.push_back({{"uri", d.uri},
                      {"device", d.device},
                      {"model", d.model},
                      {"serial", d.serial},
                      {"firmware", d.firmware}});
  }
  return lasers;
}

void write_lasers_json(const std::filesystem::path& dataset, std::span<const LaserDevice> devices,
                       std::span<const LaserEvent> events, bool off_confirmed, const std::string& error) {
  nlohmann::json log = nlohmann::json::array();
  for (const LaserEvent& e : events) {
    log.push_back({{"host_timestamp_ns", e.host_ns},
                   {"state", e.on ? "on" : "off"},
                   {"confirmed", e.confirmed},
                   {"cause", e.cause}});
  }
  nlohmann::json doc = {
      {"lasers", laser_devices_json(devices)}, {"events", log}, {"off_confirmed", off_confirmed}};
  if (!error.empty()) doc["error"] = error;
  write_file_atomically(dataset / "lasers.json", doc.dump(2) + "\n");
}

void write_frame_poses(const std::filesystem::path& dataset, std::span<const FramePoseRecord> records) {
  AtomicFile table(dataset / "frame_poses.csv");
  table.write(
      "index,timestamp_ns,host_timestamp_ns,odometry,before_ns,after_ns,x,y,z,qw,qx,qy,qz,encoder_ticks\n");
  std::vector<PoseSample> used;
  used.reserve(records.size());
  for (const FramePoseRecord& r : records) {
    const PoseMatch& m = r.pose.match;
    std::string pose = ",,,,,,";
    if (m.status == MatchStatus::Matched) {
      const Eigen::Vector3d p = m.pose.translation();
      const Eigen::Quaterniond q(m.pose.rotation());
      pose = fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", p.x(), p.y(), p.z(), q.w(),
                         q.x(), q.y(), q.z());
      // odometry.csv needs strictly increasing times; a repeated camera stamp adds nothing.
      if (used.empty() || r.frame.device_timestamp_ns > used.back().timestamp_ns) {
        used.push_back({r.frame.device_timestamp_ns, p, q.normalized()});
      }
    }
    const std::optional<double>& ticks = r.pose.encoder_ticks;
    table.write(fmt::format("{},{},{},{},{},{},{},{}\n", r.frame.index, r.frame.device_timestamp_ns,
                            r.frame.host_timestamp_ns, status_word(m.status), m.before_ns, m.after_ns, pose,
                            ticks ? fmt::format("{:.2f}", *ticks) : ""));
  }
  table.commit();
  if (!used.empty()) write_odometry_csv(dataset / "odometry.csv", used);
}

}  // namespace omniprof
