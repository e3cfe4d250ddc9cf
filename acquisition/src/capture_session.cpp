// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/acquisition/capture_session.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <mutex>
#include <thread>

#include "exposure_loop.hpp"
#include "frame_queue.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/extractor.hpp"
#include "omniprof/core/reconstruction.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_writer.hpp"
#include "omniprof/io/dataset_writer.hpp"
#include "omniprof/io/raw_frames.hpp"
#include "profile_cycle.hpp"

namespace omniprof {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

/// Extraction, reconstruction and the cloud on a thread of their own, at a lower priority:
/// recording and taking the next frame off the camera never wait for them. Frames it has no
/// room for in memory it reads back from the recording (`raw`), so the source's buffers
/// are never held for long.
class Processing {
 public:
  Processing(const SensorConfig& sensor, const CaptureOptions& o, std::optional<std::filesystem::path> raw,
             detail::ExposureLoop& exposure)
      : options_(o),
        extractor_(sensor),
        queue_(o.queue_depth, raw ? o.spill_depth : 0),
        raw_path_(std::move(raw)),
        exposure_(exposure) {
    if (exposure.mode() == ExposureMode::Multiple) cycle_.emplace(exposure.cycle_size());
    CloudWriterOptions cloud;
    cloud.rays = sensor.extraction.rays;
    cloud.base_sensor = sensor.mount;
    for (const auto& path : {o.cloud, o.mcap}) {
      if (path) clouds_.push_back(open_cloud_writer(*path, cloud));
    }
    if (!clouds_.empty()) reconstructor_.emplace(sensor);
    thread_ = std::thread([this] { run(); });
  }
  ~Processing() {
    queue_.close();
    if (thread_.joinable()) thread_.join();
  }
  Processing(const Processing&) = delete;
  Processing& operator=(const Processing&) = delete;

  /// Hands a recorded frame over, `raw_offset` saying where frames.raw holds its pixels;
  /// false when processing has failed (error() says why). A frame left with the caller
  /// was taken from the recording.
  bool submit(Frame& frame, std::optional<std::uint64_t> raw_offset) {
    if (!raw_offset || queue_.spill_capacity() == 0) return queue_.push(frame);
    if (queue_.try_push(frame)) return true;
    const FrameView& v = frame.view();
    const SpilledFrame spilled{
        frame.info(),
        {nullptr, v.width, v.height, v.width * v.bytes_per_pixel(), v.format, v.bit_depth},
        *raw_offset};
    if (!queue_.push(spilled)) return false;
    spilled_.fetch_add(1);
    return true;
  }

  /// Processes what is still queued, ends the thread and commits the cloud; returns the
  /// first error of the whole run, empty if none.
  std::string finish() {
    queue_.close();
    thread_.join();
    try {
      for (auto& cloud : clouds_) {
        if (error().empty()) cloud->commit();
      }
    } catch (const IoError& e) {
      fail(e.what());
    }
    return error();
  }

  void read_counts(CaptureStats& s) const {
    s.profiles = profiles_.load();
    s.points = points_.load();
    s.unposed = unposed_.load();
    s.spilled = spilled_.load();
    s.queue_high_water = queue_.high_water();
    s.behind_high_water = queue_.behind_high_water();
    s.merged = merged_.load();
  }

  std::string error() const {
    const std::lock_guard lock(error_mutex_);
    return error_;
  }

 private:
  void run() noexcept {
    lower_priority(options_.processing_nice);
    Frame frame;
    std::optional<SpilledFrame> spilled;
    std::optional<RawPixelReader> recording;
    Profile profile;
    std::vector<CloudPoint> points;
    while (queue_.pop(frame, spilled)) {
      try {
        if (spilled) {
          if (!recording) recording.emplace(*raw_path_);
          FrameView view = spilled->layout;
          view.data = recording->read(spilled->offset, static_cast<std::uint64_t>(view.stride) * view.height);
          process(view, spilled->info, profile, points);
        } else {
          process(frame.view(), frame.info(), profile, points);
        }
      } catch (const std::exception& e) {
        fail(fmt::format("processing frame {}: {}", spilled ? spilled->info.index : frame.info().index,
                         e.what()));
        queue_.discard();
      }
      frame.reset();
    }
  }

  // Lowering one's own priority needs no privilege; a failure only leaves it as it was.
  static void lower_priority(int nice) {
    if (nice <= 0) return;
    const auto tid = static_cast<id_t>(::gettid());
    errno = 0;
    const int now = ::getpriority(PRIO_PROCESS, tid);
    if (errno == 0) ::setpriority(PRIO_PROCESS, tid, std::min(19, now + nice));
  }

  void process(const FrameView& view, const FrameInfo& info, Profile& extracted,
               std::vector<CloudPoint>& points) {
    extractor_.extract(view, info, extracted);
    profiles_.fetch_add(1);
    exposure_.measured(extracted, view.max_value());
    // Multiple exposures: what follows sees one merged profile a cycle.
    const Profile* merged = cycle_ ? cycle_->add(extracted) : &extracted;
    if (merged == nullptr) return;
    if (cycle_) merged_.fetch_add(1);
    const Profile& profile = *merged;
    std::optional<Eigen::Isometry3d> world_base = Eigen::Isometry3d::Identity();
    if (options_.pose_for_frame) {
      // Asked for every extracted frame, cloud or not: the caller records each frame's match.
      world_base = options_.pose_for_frame(profile.frame);
    } else if (!options_.odometry.empty() && (!clouds_.empty() || options_.profile_ready)) {
      world_base = pose_at(options_.odometry, profile.frame.device_timestamp_ns);  // never extrapolated
    }
    if (options_.profile_ready) options_.profile_ready(view, profile, world_base);
    if (!world_base) {
      if (options_.pose_for_frame || !clouds_.empty()) unposed_.fetch_add(1);
      return;
    }
    if (clouds_.empty()) return;
    points.clear();
    points_.fetch_add(reconstructor_->to_world(profile, *world_base, points).points);
    for (auto& cloud : clouds_) {
      cloud->begin_frame({profile.frame.index, profile.frame.device_timestamp_ns, *world_base});
      cloud->write(points);
    }
  }

  void fail(const std::string& message) {
    const std::lock_guard lock(error_mutex_);
    if (error_.empty()) error_ = message;
  }

  const CaptureOptions& options_;
  Extractor extractor_;
  std::optional<Reconstructor> reconstructor_;
  std::vector<std::unique_ptr<CloudWriter>> clouds_;  // --cloud, --mcap
  FrameQueue queue_;
  std::optional<std::filesystem::path> raw_path_;
  std::atomic<std::uint64_t> profiles_{0};
  std::atomic<std::uint64_t> points_{0};
  std::atomic<std::uint64_t> unposed_{0};
  std::atomic<std::uint64_t> spilled_{0};
  std::atomic<std::uint64_t> merged_{0};
  detail::ExposureLoop& exposure_;
  std::optional<detail::ProfileCycle> cycle_;
  mutable std::mutex error_mutex_;
  std::string error_;
  std::thread thread_;  // last: starts once everything it uses exists
};

void write_gaps(const std::filesystem::path& path, const std::vector<SourceGap>& gaps) {
  AtomicFile file(path);
  file.write("lost_host_ns,resumed_host_ns,last_index,next_index\n");
  for (const SourceGap& g : gaps) {
    file.write(fmt::format("{},{},{},{}\n", g.lost_host_ns, g.resumed_host_ns, g.last_index, g.next_index));
  }
  file.commit();
}

}  // namespace

CaptureStats run_capture(FrameSource& source, const CaptureOptions& o) {
  // Wrong file names fail before the dataset folder is made.
  if (o.cloud) cloud_format_for(*o.cloud);
  if (o.mcap && cloud_format_for(*o.mcap) != CloudFormat::Mcap) {
    throw ConfigError("mcap", "'" + o.mcap->string() + "': a ROS 2 recording is an .mcap file");
  }
  // So do files in folders that do not exist, unless making the dataset folder makes them
  // (the dataset's own folder and those it lies in).
  namespace fs = std::filesystem;
  const fs::path dataset = fs::weakly_canonical(fs::absolute(o.output));
  for (const auto* file : {&o.cloud, &o.mcap}) {
    if (!*file) continue;
    const fs::path folder = fs::weakly_canonical(fs::absolute(**file).parent_path());
    if (std::mismatch(folder.begin(), folder.end(), dataset.begin(), dataset.end()).first != folder.end())
      check_output_folder(**file);
  }
  if (const auto input = source.input_folder(); input && paths_overlap(o.output, *input)) {
    throw ConfigError("output", "'" + o.output.string() + "' overlaps the replayed dataset '" +
                                    input->string() +
                                    "' (is it, holds it or lies inside it); choose another folder");
  }
  const SensorConfig& sensor = source.sensor();
  if (o.exposure.mode != ExposureMode::Off && !o.extract) {
    throw ConfigError("exposure",
                      std::string(to_string(o.exposure.mode)) + " exposure needs live extraction");
  }
  detail::ExposureLoop exposure(o.exposure, source.exposure_actuator(), source.describe());
  DatasetWriterOptions wo;
  wo.format = o.format;
  wo.overwrite = o.overwrite;
  wo.exposure_columns = source.exposure_actuator() != nullptr;
  DatasetWriter writer(o.output, sensor, wo);
  if (!o.odometry.empty()) writer.write_odometry(o.odometry);
  std::optional<Processing> processing;  // after the writer: the cloud may go into the dataset folder
  if (o.extract || o.cloud || o.mcap) {
    processing.emplace(
        sensor, o, o.format == ImageFormat::Raw ? std::optional(writer.raw_path()) : std::nullopt, exposure);
  }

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
    if (o.max_duration_s > 0 &&
        std::chrono::duration<double>(Clock::now() - began).count() >= o.max_duration_s)
      break;
    if (o.progress && Clock::now() >= next_progress) {
      s.elapsed_s = elapsed();
      s.source = source.counters();
      if (processing) processing->read_counts(s);
      o.progress(s);
      next_progress += seconds(o.progress_interval_s);
    }

    try {
      exposure.before_frame(s.frames, s.exposure, o.exposure_lag, o.stop);
    } catch (const Error& e) {  // the camera refused or went away: end like a write failure
      keep_error(std::string("setting the exposure: ") + e.what());
      break;
    }
    s.exposure_searching = exposure.searching();
    FetchResult r = source.next(std::chrono::milliseconds(100));
    if (r.status == FetchStatus::EndOfStream) break;
    if (r.status == FetchStatus::Lost) {
      if (!in_gap) s.gaps.push_back({monotonic_now_ns(), 0, last_index, 0});
      in_gap = true;
      if (o.max_lost_s > 0 &&
          static_cast<double>(monotonic_now_ns() - s.gaps.back().lost_host_ns) * 1e-9 >= o.max_lost_s) {
        s.error =
            fmt::format("the source has been lost for {:.1f} s, giving up on reconnecting", o.max_lost_s);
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
    s.exposure = {f.info().exposure_us, f.info().gain_db};
    s.incomplete += f.info().status == FrameStatus::Incomplete;
    s.bytes += static_cast<std::uint64_t>(f.view().stride) * static_cast<std::uint64_t>(f.view().height);
    last_index = f.info().index;
    if (processing && !processing->submit(f, writer.last_raw_offset())) break;
  }
  // The camera (and its lasers) stop with the recording; the frames still waiting are
  // already recorded and processed now, however far behind processing is.
  source.stop();
  if (o.acquisition_stopped) o.acquisition_stopped();
  s.elapsed_s = elapsed();
  s.source = source.counters();
  if (processing) {
    keep_error(processing->finish());
    processing->read_counts(s);
  }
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
