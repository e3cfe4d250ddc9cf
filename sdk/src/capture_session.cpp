#include "omniprof/capture_session.hpp"

#include <fmt/format.h>

#include <chrono>

#include "omniprof/atomic_file.hpp"
#include "omniprof/cloud_writer.hpp"
#include "omniprof/dataset_writer.hpp"
#include "omniprof/errors.hpp"
#include "omniprof/extractor.hpp"
#include "omniprof/reconstruction.hpp"

namespace omniprof {

CaptureStats run_capture(FrameSource& source, const CaptureOptions& o) {
  const SensorConfig& sensor = source.sensor();
  DatasetWriterOptions wo;
  wo.format = o.format;
  wo.overwrite = o.overwrite;
  DatasetWriter writer(o.output, sensor, wo);
  if (!o.odometry.empty()) writer.write_odometry(o.odometry);
  std::optional<Extractor> extractor;
  if (o.extract || o.cloud) extractor.emplace(sensor);
  std::optional<Reconstructor> reconstructor;
  std::unique_ptr<CloudWriter> cloud;
  if (o.cloud) {
    reconstructor.emplace(sensor);
    cloud = open_cloud_writer(*o.cloud);
  }

  CaptureStats s;
  Profile profile;
  std::vector<CloudPoint> points;
  bool in_gap = false;
  std::uint64_t last_index = 0;
  using Clock = std::chrono::steady_clock;
  const auto began = Clock::now();
  std::optional<Clock::time_point> first;
  auto next_progress = began + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.progress_interval_s));
  const auto elapsed = [&] {
    return first ? std::chrono::duration<double>(Clock::now() - *first).count() : 0.0;
  };

  source.start();
  for (;;) {
    if (o.stop != nullptr && o.stop->load()) {
      s.stopped = true;
      break;
    }
    if (o.max_frames > 0 && s.frames >= o.max_frames) break;
    if (o.max_duration_s > 0 && std::chrono::duration<double>(Clock::now() - began).count() >= o.max_duration_s) break;
    if (o.progress && Clock::now() >= next_progress) {
      s.elapsed_s = elapsed();
      s.source = source.counters();
      o.progress(s);
      next_progress += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.progress_interval_s));
    }

    FetchResult r = source.next(std::chrono::milliseconds(100));
    if (r.status == FetchStatus::EndOfStream) break;
    if (r.status == FetchStatus::Lost) {
      if (!in_gap) s.gaps.push_back({monotonic_now_ns(), 0, last_index, 0});
      in_gap = true;
      continue;
    }
    if (r.status != FetchStatus::Frame) continue;

    const Frame& f = r.frame;
    if (!first) first = Clock::now();
    if (in_gap) {
      s.gaps.back().resumed_host_ns = f.info().host_timestamp_ns;
      s.gaps.back().next_index = f.info().index;
      in_gap = false;
    }
    try {
      writer.write_frame(f.view(), f.info());
    } catch (const IoError& e) {
      s.error = e.what();
      break;
    }
    ++s.frames;
    s.incomplete += f.info().status == FrameStatus::Incomplete;
    s.bytes += static_cast<std::uint64_t>(f.view().stride) * static_cast<std::uint64_t>(f.view().height);
    last_index = f.info().index;
    if (!extractor) continue;
    extractor->extract(f.view(), f.info(), profile);
    ++s.profiles;
    if (!cloud) continue;
    Eigen::Isometry3d world_base = Eigen::Isometry3d::Identity();
    if (!o.odometry.empty()) {
      const auto pose = pose_at(o.odometry, f.info().device_timestamp_ns);
      if (!pose) continue;  // outside the odometry's time span: never extrapolated
      world_base = *pose;
    }
    points.clear();
    s.points += reconstructor->to_world(profile, world_base, points).points;
    try {
      cloud->write(points);
    } catch (const IoError& e) {
      s.error = e.what();
      break;
    }
  }
  source.stop();
  s.elapsed_s = elapsed();
  s.source = source.counters();
  try {
    writer.close();
  } catch (const IoError& e) {
    if (s.error.empty()) s.error = e.what();
  }
  if (!s.gaps.empty()) {
    try {
      AtomicFile gaps(o.output / "gaps.csv");
      gaps.write("lost_host_ns,resumed_host_ns,last_index,next_index\n");
      for (const CaptureGap& g : s.gaps) {
        gaps.write(fmt::format("{},{},{},{}\n", g.lost_host_ns, g.resumed_host_ns, g.last_index, g.next_index));
      }
      gaps.commit();
    } catch (const IoError& e) {
      if (s.error.empty()) s.error = e.what();
    }
  }
  if (cloud) {
    try {
      cloud->commit();
    } catch (const IoError& e) {
      if (s.error.empty()) s.error = e.what();
    }
  }
  return s;
}

}  // namespace omniprof
