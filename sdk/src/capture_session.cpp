#include "omniprof/capture_session.hpp"

#include <fmt/format.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "omniprof/atomic_file.hpp"
#include "omniprof/cloud_writer.hpp"
#include "omniprof/dataset_writer.hpp"
#include "omniprof/errors.hpp"
#include "omniprof/extractor.hpp"
#include "omniprof/frame_queue.hpp"
#include "omniprof/reconstruction.hpp"

namespace omniprof {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/// Extraction, reconstruction and the cloud on a thread of their own: recording and
/// taking the next frame off the camera never wait for them.
class Processing {
 public:
  Processing(const SensorConfig& sensor, const CaptureOptions& o)
      : options_(o), extractor_(sensor), queue_(o.queue_depth) {
    if (o.cloud) {
      reconstructor_.emplace(sensor);
      cloud_ = open_cloud_writer(*o.cloud);
    }
    thread_ = std::thread([this] { run(); });
  }
  ~Processing() {
    queue_.close();
    if (thread_.joinable()) thread_.join();
  }
  Processing(const Processing&) = delete;
  Processing& operator=(const Processing&) = delete;

  /// Hands a recorded frame over; false when processing has failed (error() says why).
  bool submit(Frame& frame) { return queue_.push(frame); }

  /// Processes what is still queued, ends the thread and commits the cloud; returns the
  /// first error of the whole run, empty if none.
  std::string finish() {
    queue_.close();
    thread_.join();
    if (cloud_ && error().empty()) {
      try {
        cloud_->commit();
      } catch (const IoError& e) {
        fail(e.what());
      }
    }
    return error();
  }

  void read_counts(CaptureStats& s) const {
    s.profiles = profiles_.load();
    s.points = points_.load();
    s.unposed = unposed_.load();
    s.queue_high_water = queue_.high_water();
  }

  std::string error() const {
    const std::lock_guard lock(error_mutex_);
    return error_;
  }

 private:
  void run() noexcept {
    Frame frame;
    Profile profile;
    std::vector<CloudPoint> points;
    while (queue_.pop(frame)) {
      try {
        process(frame, profile, points);
      } catch (const std::exception& e) {
        fail(fmt::format("processing frame {}: {}", frame.info().index, e.what()));
        queue_.discard();
      }
      frame.reset();
    }
  }

  void process(const Frame& f, Profile& profile, std::vector<CloudPoint>& points) {
    extractor_.extract(f.view(), f.info(), profile);
    profiles_.fetch_add(1);
    Eigen::Isometry3d world_base = Eigen::Isometry3d::Identity();
    if (options_.pose_for_frame) {
      // Asked for every extracted frame, cloud or not: the caller records each frame's match.
      const auto pose = options_.pose_for_frame(f.info());
      if (!pose) {
        unposed_.fetch_add(1);
        return;
      }
      world_base = *pose;
    }
    if (!cloud_) return;
    if (!options_.pose_for_frame && !options_.odometry.empty()) {
      const auto pose = pose_at(options_.odometry, f.info().device_timestamp_ns);
      if (!pose) {  // outside the odometry's time span: never extrapolated
        unposed_.fetch_add(1);
        return;
      }
      world_base = *pose;
    }
    points.clear();
    points_.fetch_add(reconstructor_->to_world(profile, world_base, points).points);
    cloud_->write(points);
  }

  void fail(const std::string& message) {
    const std::lock_guard lock(error_mutex_);
    if (error_.empty()) error_ = message;
  }

  const CaptureOptions& options_;
  Extractor extractor_;
  std::optional<Reconstructor> reconstructor_;
  std::unique_ptr<CloudWriter> cloud_;
  FrameQueue queue_;
  std::atomic<std::uint64_t> profiles_{0};
  std::atomic<std::uint64_t> points_{0};
  std::atomic<std::uint64_t> unposed_{0};
  mutable std::mutex error_mutex_;
  std::string error_;
  std::thread thread_;  // last: starts once everything it uses exists
};

void write_gaps(const std::filesystem::path& path, const std::vector<CaptureGap>& gaps) {
  AtomicFile file(path);
  file.write("lost_host_ns,resumed_host_ns,last_index,next_index\n");
  for (const CaptureGap& g : gaps) {
    file.write(fmt::format("{},{},{},{}\n", g.lost_host_ns, g.resumed_host_ns, g.last_index, g.next_index));
  }
  file.commit();
}

}  // namespace

CaptureStats run_capture(FrameSource& source, const CaptureOptions& o) {
  const SensorConfig& sensor = source.sensor();
  DatasetWriterOptions wo;
  wo.format = o.format;
  wo.overwrite = o.overwrite;
  DatasetWriter writer(o.output, sensor, wo);
  if (!o.odometry.empty()) writer.write_odometry(o.odometry);
  std::optional<Processing> processing;  // after the writer: the cloud may go into the dataset folder
  if (o.extract || o.cloud) processing.emplace(sensor, o);

  CaptureStats s;
  const auto keep_error = [&s](const std::string& message) {
    if (s.error.empty()) s.error = message;
  };
  bool in_gap = false;
  std::uint64_t last_index = 0;
  const auto began = Clock::now();
  std::optional<Clock::time_point> first;
  auto next_progress = began + seconds(o.progress_interval_s);
  const auto elapsed = [&] {
    return first ? std::chrono::duration<double>(Clock::now() - *first).count() : 0.0;
  };

  if (o.acquisition_started) o.acquisition_started();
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
      if (processing) processing->read_counts(s);
      o.progress(s);
      next_progress += seconds(o.progress_interval_s);
    }

    FetchResult r = source.next(std::chrono::milliseconds(100));
    if (r.status == FetchStatus::EndOfStream) break;
    if (r.status == FetchStatus::Lost) {
      if (!in_gap) s.gaps.push_back({monotonic_now_ns(), 0, last_index, 0});
      in_gap = true;
      if (o.max_lost_s > 0 && static_cast<double>(monotonic_now_ns() - s.gaps.back().lost_host_ns) * 1e-9 >= o.max_lost_s) {
        s.error = fmt::format("the source has been lost for {:.1f} s, giving up on reconnecting", o.max_lost_s);
        break;
      }
      continue;
    }
    if (r.status != FetchStatus::Frame) continue;

    Frame& f = r.frame;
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
    if (processing && !processing->submit(f)) break;
  }
  // Frames still queued are processed before the camera stops: they are already recorded.
  if (processing) {
    keep_error(processing->finish());
    processing->read_counts(s);
  }
  source.stop();
  if (o.acquisition_stopped) o.acquisition_stopped();
  s.elapsed_s = elapsed();
  s.source = source.counters();
  try {
    writer.close();
  } catch (const IoError& e) {
    keep_error(e.what());
  }
  if (!s.gaps.empty()) {
    try {
      write_gaps(o.output / "gaps.csv", s.gaps);
    } catch (const IoError& e) {
      keep_error(e.what());
    }
  }
  return s;
}

}  // namespace omniprof
