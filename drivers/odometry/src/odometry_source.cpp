// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/odometry_source.hpp"

#include <limits>

namespace omniprof {

OdometrySource::OdometrySource(OdometryConfig config)
    : config_(config), buffer_(config.buffer), clock_(config.clock) {}

OdometryHealth OdometrySource::health() const {
  OdometryHealth h;
  h.buffer = buffer_.counters();
  const std::lock_guard lock(mutex_);
  h.connected = connected_;
  h.decoder = decoder_;
  h.reconnects = reconnects_;
  h.clock_offset_ns =
      config_.clock_mode == ClockMode::Host ? std::optional<std::int64_t>(0) : clock_.offset_ns();
  h.time_outliers = clock_.outliers() + host_outliers_;
  h.clock_restarts = clock_.restarts();
  h.last_receive_ns = last_receive_ns_;
  h.last_error = last_error_;
  return h;
}

PoseMatch OdometrySource::match_host_time(std::int64_t host_ns) {
  return match_host_time(host_ns, std::chrono::milliseconds(0));
}

PoseMatch OdometrySource::match_host_time(std::int64_t host_ns, std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  std::unique_lock lock(mutex_);
  for (;;) {
    const std::uint64_t seen = generation_;
    const std::optional<std::int64_t> offset =
        config_.clock_mode == ClockMode::Host ? std::optional<std::int64_t>(0) : clock_.offset_ns();
    // Without a clock offset no sample can be placed on the frame's time line.
    const PoseMatch m = offset ? buffer_.peek(host_ns - *offset)
                               : PoseMatch{MatchStatus::NotYet, Eigen::Isometry3d::Identity(), -1, -1};
    if (m.status != MatchStatus::NotYet || std::chrono::steady_clock::now() >= deadline) {
      buffer_.count(m.status);
      return m;
    }
    changed_.wait_until(lock, deadline, [&] { return generation_ != seen; });
  }
}

bool OdometrySource::wait_until(const std::function<bool(const OdometryHealth&)>& condition,
                                std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(mutex_);
  for (;;) {
    // The generation taken before evaluating makes a change during the
    // evaluation wake the wait below instead of being lost.
    const std::uint64_t seen = generation_;
    lock.unlock();
    if (condition(health())) return true;
    lock.lock();
    if (!changed_.wait_until(lock, deadline, [&] { return generation_ != seen; })) {
      lock.unlock();
      return condition(health());
    }
  }
}

bool OdometrySource::plausible_in_time(const PoseSample& sample, std::int64_t host_receive_ns) {
  if (config_.clock_mode == ClockMode::Estimate) return clock_.add(sample.timestamp_ns, host_receive_ns);
  // Host stamps: a sample cannot arrive (much) before it was taken. An old one is still
  // a true pose of its time.
  const bool ok = difference_within(host_receive_ns, sample.timestamp_ns, config_.clock.max_early_ns,
                                    std::numeric_limits<std::int64_t>::max());
  if (!ok) ++host_outliers_;
  return ok;
}

void OdometrySource::ingest(const PoseSample& sample, std::int64_t host_receive_ns) {
  bool accepted = false;
  {
    const std::lock_guard lock(mutex_);
    accepted = plausible_in_time(sample, host_receive_ns);
    last_receive_ns_ = host_receive_ns;
  }
  // An outlier in time never reaches the buffer: adopted as its newest sample, it would make
  // every later one "out of order".
  if (accepted) buffer_.push(sample);
  {
    const std::lock_guard lock(mutex_);
    ++generation_;
  }
  changed_.notify_all();
}

void OdometrySource::ingest_recorded(const PoseSample& sample) {
  buffer_.push(sample);
  {
    const std::lock_guard lock(mutex_);
    ++generation_;
  }
  changed_.notify_all();
}

void OdometrySource::set_connected(bool connected, const std::string& error) {
  {
    const std::lock_guard lock(mutex_);
    if (connected && !connected_ && ever_connected_) ++reconnects_;
    if (connected) ever_connected_ = true;
    connected_ = connected;
    if (!error.empty()) last_error_ = error;
    ++generation_;
  }
  changed_.notify_all();
}

void OdometrySource::set_decoder_counters(const DecoderCounters& counters) {
  {
    const std::lock_guard lock(mutex_);
    decoder_ = counters;
    ++generation_;
  }
  changed_.notify_all();
}

}  // namespace omniprof
