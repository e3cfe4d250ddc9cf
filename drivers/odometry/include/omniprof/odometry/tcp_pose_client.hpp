// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Odometry from a TCP server (the robot's controller): connects, reads the
// stream, and on any loss reconnects with exponential back-off until destroyed.
#include <cstdint>
#include <memory>
#include <string>

#include "omniprof/odometry/odometry_source.hpp"

namespace omniprof {

class TcpPoseClient final : public OdometrySource {
 public:
  /// Starts connecting at once; never throws for an unreachable peer (health()
  /// says so), only ConfigError for a bad configuration.
  TcpPoseClient(std::string host, std::uint16_t port, OdometryConfig config = {});
  ~TcpPoseClient() override;

  std::string describe() const override;

 private:
  struct Impl;
  std::string host_;
  std::uint16_t port_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniprof
