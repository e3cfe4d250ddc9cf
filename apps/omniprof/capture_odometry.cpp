#include "capture_odometry.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/odometry/open_odometry.hpp"
#include "omniprof/odometry/serial_encoder_source.hpp"

namespace omniprof::cli {
namespace {

// frame_poses.csv words (no blanks, unlike to_string()).
const char* status_word(MatchStatus s) {
  switch (s) {
    case MatchStatus::Matched: return "matched";
    case MatchStatus::Unsynchronised: return "unsynchronised";
    case MatchStatus::NotYet: return "not_yet";
    case MatchStatus::TooOld: return "too_old";
  }
  return "too_old";
}

}  // namespace

CaptureOdometry::CaptureOdometry(const std::string& uri, std::chrono::milliseconds latency)
    : source_(open_odometry(uri)), latency_(latency) {
  encoder_ = dynamic_cast<SerialEncoderSource*>(source_.get());
  records_.reserve(1 << 14);
}

CaptureOdometry::~CaptureOdometry() = default;

bool CaptureOdometry::wait_ready(std::chrono::milliseconds timeout) {
  return source_->wait_until(
      [](const OdometryHealth& h) { return h.buffer.accepted > 0 && h.clock_offset_ns.has_value(); }, timeout);
}

std::optional<Eigen::Isometry3d> CaptureOdometry::pose_for(const FrameInfo& info) {
  // Wait at most until the frame's time + T_s + latency: by then the sample after it has
  // arrived or will not be within T_s of it anyway.
  const std::int64_t until = info.host_timestamp_ns + source_->config().buffer.sync_threshold_ns +
                             std::chrono::nanoseconds(latency_).count();
  const auto wait = std::chrono::milliseconds(std::max<std::int64_t>(0, (until - monotonic_now_ns()) / 1'000'000));
  Record r{info, source_->match_host_time(info.host_timestamp_ns, wait), std::nullopt};
  if (encoder_ != nullptr && r.match.status == MatchStatus::Matched) r.ticks = encoder_->ticks_at(r.match.pose.translation());
  records_.push_back(r);
  if (r.match.status != MatchStatus::Matched) return std::nullopt;
  return r.match.pose;
}

std::string CaptureOdometry::progress_text() {
  const OdometryHealth h = source_->health();
  const std::int64_t now = monotonic_now_ns();
  if (rate_ns_ > 0 && now > rate_ns_) {
    rate_hz_ = static_cast<double>(h.buffer.accepted - rate_samples_) * 1e9 / static_cast<double>(now - rate_ns_);
  }
  rate_samples_ = h.buffer.accepted;
  rate_ns_ = now;
  const std::string age =
      h.last_receive_ns ? fmt::format("{} ms", (now - *h.last_receive_ns) / 1'000'000) : std::string("-");
  return fmt::format("odom {:.1f} Hz  age {}  matched {}  unmatched {}  gaps {}{}", rate_hz_, age, h.buffer.matched,
                     h.buffer.unmatched, h.buffer.gaps, h.connected ? "" : "  ODOMETRY DOWN");
}

nlohmann::json CaptureOdometry::json() const {
  const OdometryHealth h = source_->health();
  nlohmann::json doc = {{"source", source_->describe()},
                        {"connected", h.connected},
                        {"samples", h.buffer.accepted},
                        {"matched", h.buffer.matched},
                        {"unmatched", h.buffer.unmatched},
                        {"gaps", h.buffer.gaps},
                        {"longest_gap_ms", static_cast<double>(h.buffer.longest_gap_ns) / 1e6},
                        {"duplicates", h.buffer.duplicates},
                        {"out_of_order", h.buffer.out_of_order},
                        {"invalid", h.buffer.invalid},
                        {"time_outliers", h.time_outliers},
                        {"malformed", h.decoder.malformed},
                        {"reconnects", h.reconnects},
                        {"sync_ms", static_cast<double>(source_->config().buffer.sync_threshold_ns) / 1e6}};
  doc["clock_offset_ns"] = h.clock_offset_ns ? nlohmann::json(*h.clock_offset_ns) : nlohmann::json(nullptr);
  doc["last_age_ms"] = h.last_receive_ns ? nlohmann::json(static_cast<double>(monotonic_now_ns() - *h.last_receive_ns) / 1e6)
                                         : nlohmann::json(nullptr);
  if (!h.last_error.empty()) doc["last_error"] = h.last_error;
  return doc;
}

void CaptureOdometry::write(const std::filesystem::path& dataset) const {
  AtomicFile table(dataset / "frame_poses.csv");
  table.write("index,timestamp_ns,host_timestamp_ns,odometry,before_ns,after_ns,x,y,z,qw,qx,qy,qz,encoder_ticks\n");
  std::vector<PoseSample> used;
  used.reserve(records_.size());
  for (const Record& r : records_) {
    std::string pose = ",,,,,,";
    if (r.match.status == MatchStatus::Matched) {
      const Eigen::Vector3d p = r.match.pose.translation();
      const Eigen::Quaterniond q(r.match.pose.rotation());
      pose = fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", p.x(), p.y(), p.z(), q.w(), q.x(), q.y(),
                         q.z());
      // odometry.csv needs strictly increasing times; a repeated camera stamp adds nothing.
      if (used.empty() || r.frame.device_timestamp_ns > used.back().timestamp_ns) {
        used.push_back({r.frame.device_timestamp_ns, p, q.normalized()});
      }
    }
    table.write(fmt::format("{},{},{},{},{},{},{},{}\n", r.frame.index, r.frame.device_timestamp_ns,
                            r.frame.host_timestamp_ns, status_word(r.match.status), r.match.before_ns,
                            r.match.after_ns, pose, r.ticks ? fmt::format("{:.2f}", *r.ticks) : ""));
  }
  table.commit();
  if (!used.empty()) write_odometry_csv(dataset / "odometry.csv", used);
}

}  // namespace omniprof::cli
