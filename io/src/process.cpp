// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/process.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_writer.hpp"
#include "omniprof/io/dataset_reader.hpp"

namespace omniprof {
namespace {

using Clock = std::chrono::steady_clock;

void write_frame(std::span<CloudWriter* const> writers, const CloudFrame& frame,
                 std::span<const CloudPoint> points) {
  for (auto* writer : writers) {
    writer->begin_frame(frame);
    writer->write(points);
  }
}

// One frame's result, in a ring of slots that the workers fill and the writer empties.
struct Slot {
  bool ready = false;
  bool skipped = false;
  bool incomplete = false;
  std::vector<CloudPoint> points;  // capacity kept from frame to frame
  CloudFrame frame;
  ReconstructionCounts counts;
  int rays_in_fan = 0;
  int rays_with_peak = 0;
};

class Pipeline {
 public:
  Pipeline(const ProcessOptions& options, const DatasetReader& reader, std::span<CloudWriter* const> writers,
           FrameRange range, int threads)
      : options_(options),
        reader_(reader),
        writers_(writers),
        range_(range),
        extractor_(reader.sensor(), options.extraction),
        reconstructor_(reader.sensor(), options.reconstruction),
        threads_(threads),
        slots_(static_cast<std::size_t>(2 * threads + 2)) {}

  std::vector<SensorFrameCloud>& held() { return held_; }

  ProcessSummary run() {
    const auto start = Clock::now();
    std::vector<std::thread> workers;
    workers.reserve(threads_);
    ProcessSummary summary;
    summary.min_frame_coverage = 1.0;
    try {
      // A thread the system refuses fails the run; the ones started are joined below.
      for (int i = 0; i < threads_; ++i) workers.emplace_back([this] { work(); });
      write_in_order(summary, start);
    } catch (...) {
      fail(std::current_exception());
    }
    for (auto& w : workers) w.join();
    if (error_) std::rethrow_exception(error_);
    if (summary.processed_frames == 0) summary.min_frame_coverage = 0;
    summary.frames = range_.size();
    summary.ignored_tail = reader_.ignored_tail();
    summary.threads = threads_;
    summary.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    summary.fps = summary.seconds > 0 ? static_cast<double>(summary.frames) / summary.seconds : 0;
    return summary;
  }

 private:
  void fail(std::exception_ptr e) {
    const std::lock_guard lock(mutex_);
    if (!error_) error_ = e;
    changed_.notify_all();
  }

  void work() {
    DecodeBuffer buffer;
    Profile profile;
    const auto& odometry = reader_.odometry();
    try {
      while (true) {
        const std::size_t i = next_.fetch_add(1);  // position in the range
        if (i >= range_.size()) return;
        const std::size_t k = range_.begin + i;
        Slot* slot = nullptr;
        {
          // Bounded look-ahead: wait until the writer has emptied this frame's slot.
          std::unique_lock lock(mutex_);
          changed_.wait(lock, [&] { return error_ || i < written_ + slots_.size(); });
          if (error_) return;
          slot = &slots_[i % slots_.size()];
        }
        const FrameInfo& info = reader_.info(k);
        slot->points.clear();
        slot->counts = {};
        slot->skipped = false;
        slot->incomplete = info.status != FrameStatus::Ok;
        Eigen::Isometry3d& world_base = slot->frame.world_base;
        world_base = Eigen::Isometry3d::Identity();
        slot->frame.index = info.index;
        slot->frame.timestamp_ns = info.device_timestamp_ns;
        if (reader_.pose_flagged(k)) {
          slot->skipped = true;  // the live odometry had no synchronised pose for it
        } else if (!odometry.empty()) {
          const auto pose = pose_at(odometry, info.device_timestamp_ns);
          slot->skipped = !pose.has_value();
          if (pose) world_base = *pose;
        }
        if (!slot->skipped) {
          const FrameView view = reader_.read(k, buffer);
          extractor_.extract(view, info, profile);
          slot->rays_in_fan = profile.rays_in_fan;
          slot->rays_with_peak = profile.rays_with_peak;
          slot->counts = options_.refine ? reconstructor_.to_sensor(profile, slot->points)
                                         : reconstructor_.to_world(profile, world_base, slot->points);
        }
        const std::lock_guard lock(mutex_);
        slot->ready = true;
        changed_.notify_all();
      }
    } catch (...) {
      fail(std::current_exception());
    }
  }

  void write_in_order(ProcessSummary& s, Clock::time_point start) {
    ProcessProgress progress;
    progress.frames_total = range_.size();
    for (std::size_t i = 0; i < range_.size(); ++i) {
      if (options_.stop != nullptr && options_.stop->load()) {
        throw Interrupted(fmt::format("interrupted after {} of {} frames", i, range_.size()));
      }
      Slot& slot = slots_[i % slots_.size()];
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return error_ || slot.ready; });
        if (error_) return;
      }
      if (slot.skipped) {
        ++s.skipped_frames;
      } else {
        if (options_.refine) {
          held_.push_back({slot.frame, std::move(slot.points)});
        } else {
          write_frame(writers_, slot.frame, slot.points);
        }
        ++s.processed_frames;
        s.incomplete_frames += slot.incomplete ? 1 : 0;
        s.points += slot.counts.points;
        s.filtered_points += slot.counts.filtered;
        s.invalid_points += slot.counts.invalid;
        s.rays_in_fan += static_cast<std::uint64_t>(slot.rays_in_fan);
        s.rays_with_peak += static_cast<std::uint64_t>(slot.rays_with_peak);
        if (slot.rays_in_fan > 0) {
          s.min_frame_coverage =
              std::min(s.min_frame_coverage, static_cast<double>(slot.rays_with_peak) / slot.rays_in_fan);
        }
      }
      {
        const std::lock_guard lock(mutex_);
        slot.ready = false;
        ++written_;
        changed_.notify_all();
      }
      if (options_.progress) {
        progress.frames_done = i + 1;
        progress.points = s.points;
        progress.skipped_frames = s.skipped_frames;
        progress.seconds = std::chrono::duration<double>(Clock::now() - start).count();
        options_.progress(progress);
      }
    }
  }

  const ProcessOptions& options_;
  const DatasetReader& reader_;
  std::span<CloudWriter* const> writers_;
  const FrameRange range_;
  const Extractor extractor_;
  const Reconstructor reconstructor_;
  const int threads_;
  std::vector<Slot> slots_;
  std::atomic<std::size_t> next_{0};
  std::mutex mutex_;
  std::condition_variable changed_;
  std::size_t written_ = 0;  // frames of the range written; guarded by mutex_
  std::exception_ptr error_;
  std::vector<SensorFrameCloud> held_;  // with options.refine: the frames until the last one
};

// The held sensor-frame points through their (refined) poses, in frame order.
void write_posed(std::vector<SensorFrameCloud>& frames, const Eigen::Isometry3d& mount,
                 std::span<CloudWriter* const> writers) {
  for (auto& held : frames) {
    const Eigen::Isometry3d pose = held.frame.world_base * mount;
    for (auto& p : held.points) {
      const Eigen::Vector3f w = (pose * Eigen::Vector3d(p.x, p.y, p.z)).cast<float>();
      p.x = w.x();
      p.y = w.y();
      p.z = w.z();
    }
    write_frame(writers, held.frame, held.points);
  }
}

}  // namespace

ProcessSummary process_frames(const DatasetReader& reader, const ProcessOptions& options,
                              std::span<CloudWriter* const> writers) {
  if (options.threads < 0 || options.threads > kMaxProcessThreads) {
    throw ConfigError("threads", fmt::format("must be between 0 (one per core) and {}, got {}",
                                             kMaxProcessThreads, options.threads));
  }
  const FrameRange range = options.frames.value_or(FrameRange{0, reader.size()});
  if (range.begin > range.end || range.end > reader.size()) {
    throw ConfigError("frames", fmt::format("range [{}, {}) is outside the dataset's {} frames", range.begin,
                                            range.end, reader.size()));
  }
  const int threads = options.threads > 0
                          ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Pipeline pipeline(options, reader, writers, range, threads);
  ProcessSummary summary = pipeline.run();
  if (options.refine) {
    options.refine(pipeline.held(), reader.sensor());
    write_posed(pipeline.held(), reader.sensor().mount, writers);
  }
  return summary;
}

ProcessSummary process_dataset(const ProcessOptions& options) {
  if (options.outputs.empty()) throw ConfigError("output", "no output file given");
  for (const auto& output : options.outputs) {
    cloud_format_for(output);  // a wrong extension fails before any work
    remove_stale_temporaries(output);
  }
  DatasetReaderOptions reader_options;
  reader_options.sensor = options.sensor;
  const DatasetReader reader(options.dataset, reader_options);
  CloudWriterOptions cloud = options.cloud;
  cloud.rays = reader.sensor().extraction.rays;
  cloud.base_sensor = reader.sensor().mount;
  std::vector<std::unique_ptr<CloudWriter>> writers;
  std::vector<CloudWriter*> sinks;
  for (const auto& output : options.outputs) {
    writers.push_back(open_cloud_writer(output, cloud));
    sinks.push_back(writers.back().get());
  }
  ProcessSummary summary = process_frames(reader, options, sinks);
  // A failed commit leaves the files committed before it: each is complete in itself.
  for (auto& writer : writers) writer->commit();
  return summary;
}

}  // namespace omniprof
