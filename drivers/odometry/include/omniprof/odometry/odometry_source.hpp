// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A live odometry link (TCP, UDP, serial encoder, or a CSV file standing in for
// one): receives T_world_base samples on its own thread into a PoseBuffer and
// answers "where was the robot when this frame arrived?".
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "omniprof/core/clock.hpp"
#include "omniprof/odometry/clock_offset.hpp"
#include "omniprof/odometry/pose_buffer.hpp"
#include "omniprof/odometry/pose_stream_decoder.hpp"

namespace omniprof {

enum class ClockMode : std::uint8_t {
  Estimate,  ///< sender stamps in its own clock; the offset to the host is estimated
  Host,      ///< stamps are already this host's monotonic clock (or the host stamped them)
};

struct OdometryConfig {
  PoseBufferConfig buffer;
  ClockOffsetConfig clock;
  ClockMode clock_mode = ClockMode::Estimate;
  PoseWireFormat format = PoseWireFormat::Line;
  std::size_t max_line = 256;                   ///< longer lines are dropped and counted
  std::size_t max_datagram = 8192;              ///< UDP: longer datagrams are dropped and counted
  std::chrono::milliseconds backoff_min{100};   ///< first reconnection delay
  std::chrono::milliseconds backoff_max{2000};  ///< delays double up to this
};

struct OdometryHealth {
  bool connected = false;
  PoseBufferCounters buffer;
  DecoderCounters decoder;
  std::uint64_t reconnects = 0;                 ///< successful connections after the first
  std::optional<std::int64_t> clock_offset_ns;  ///< host = sender + offset (0 in Host mode)
  std::uint64_t time_outliers = 0;              ///< samples rejected for an absurd time stamp
  std::uint64_t clock_restarts = 0;             ///< times the sender's clock jumped and was followed
  std::optional<std::int64_t> last_receive_ns;  ///< host monotonic time of the last sample
  std::string last_error;                       ///< why the link last went down
};

class OdometrySource {
 public:
  virtual ~OdometrySource() = default;
  OdometrySource(const OdometrySource&) = delete;
  OdometrySource& operator=(const OdometrySource&) = delete;

  /// "tcp://127.0.0.1:5000", "udp://127.0.0.1:5001", "serial:/dev/ttyUSB1", "csv:run/odometry.csv".
  virtual std::string describe() const = 0;
  /// The (fractional) count of a track encoder at a position, for a source that counts
  /// ticks (frame_poses.csv's encoder_ticks); nullopt for the others.
  virtual std::optional<double> encoder_ticks_at(const Eigen::Vector3d& /*position*/) const {
    return std::nullopt;
  }

  OdometryHealth health() const;
  /// The pose at host monotonic time `host_ns`, via the current clock offset and
  /// the T_s rule; NotYet while the offset is still unknown.
  PoseMatch match_host_time(std::int64_t host_ns);
  /// The same, but while the frame is newer than the newest sample (the sample after it is
  /// usually still in flight) it waits up to `wait` for more odometry; counted once.
  PoseMatch match_host_time(std::int64_t host_ns, std::chrono::milliseconds wait);
  /// Blocks until `condition(health())` holds or the timeout; returns whether it held.
  bool wait_until(const std::function<bool(const OdometryHealth&)>& condition,
                  std::chrono::milliseconds timeout);
  PoseBuffer& buffer() { return buffer_; }
  const OdometryConfig& config() const { return config_; }

 protected:
  explicit OdometrySource(OdometryConfig config);
  /// A decoded sample stamped by the sender, received at `host_receive_ns`.
  void ingest(const PoseSample& sample, std::int64_t host_receive_ns);
  /// A sample from a recording (odometry.csv): its stamp is the record, not a live time.
  void ingest_recorded(const PoseSample& sample);
  void set_connected(bool connected, const std::string& error = {});
  void set_decoder_counters(const DecoderCounters& counters);

 private:
  bool plausible_in_time(const PoseSample& sample, std::int64_t host_receive_ns);  // under mutex_

  OdometryConfig config_;
  PoseBuffer buffer_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  ClockOffsetEstimator clock_;
  std::uint64_t host_outliers_ = 0;  // ClockMode::Host samples rejected for their time
  bool connected_ = false;
  bool ever_connected_ = false;
  std::uint64_t reconnects_ = 0;
  DecoderCounters decoder_;
  std::optional<std::int64_t> last_receive_ns_;
  std::string last_error_;
  std::uint64_t generation_ = 0;  // bumped on every change wait_until() may care about
};

}  // namespace omniprof
