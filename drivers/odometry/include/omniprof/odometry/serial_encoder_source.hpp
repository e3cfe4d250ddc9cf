// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A wheel or track encoder counter on a serial line: one line per reading,
// "<ticks>" (stamped by this host on arrival) or "<timestamp_ns>,<ticks>"
// (stamped by the counter). Ticks become distance along a straight track.
#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string_view>
#include <thread>

#include "omniprof/odometry/odometry_source.hpp"
#include "omniprof/serial/serial_line.hpp"

namespace omniprof {

struct SerialEncoderConfig {
  SerialLineConfig line;
  double mm_per_tick = 0;                            ///< calibrated; required, non-zero
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   ///< track direction in the world frame (unit)
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< position at tick 0, metres
};

struct EncoderReading {
  std::optional<std::int64_t> timestamp_ns;  ///< when the counter stamps its readings
  std::int64_t ticks = 0;
};

/// nullopt for anything but "<ticks>" or "<timestamp_ns>,<ticks>".
std::optional<EncoderReading> parse_encoder_line(std::string_view line);

class SerialEncoderSource final : public OdometrySource {
 public:
  /// The clock mode follows `config.clock_mode`: Estimate for counter-stamped
  /// lines, Host for host-stamped ones. Reopens the port after a loss.
  SerialEncoderSource(SerialEncoderConfig encoder, OdometryConfig config = {});
  ~SerialEncoderSource() override;

  std::string describe() const override;
  /// Encoder count of the latest reading (for frames triggered by the encoder).
  std::optional<std::int64_t> latest_ticks() const;
  /// The pose for a count.
  PoseSample pose_for(std::int64_t ticks, std::int64_t timestamp_ns) const;
  /// The (fractional) count at a position on the track: the inverse of pose_for(), for an
  /// interpolated pose (the count of a frame between two readings).
  double ticks_at(const Eigen::Vector3d& position) const;
  std::optional<double> encoder_ticks_at(const Eigen::Vector3d& position) const override {
    return ticks_at(position);
  }

 private:
  void run();

  SerialEncoderConfig encoder_;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> latest_ticks_{0};
  std::atomic<bool> have_ticks_{false};
  std::thread thread_;
};

}  // namespace omniprof
