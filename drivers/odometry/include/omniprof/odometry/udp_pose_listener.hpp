// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Odometry datagrams (one or more lines, or binary packets, per datagram).
// Binds to 127.0.0.1 unless another address is given explicitly.
#include <cstdint>
#include <memory>
#include <string>

#include "omniprof/odometry/odometry_source.hpp"

namespace omniprof {

class UdpPoseListener final : public OdometrySource {
 public:
  /// Port 0 picks a free port (local_port() tells which); throws DeviceError
  /// when the address cannot be bound.
  UdpPoseListener(std::string bind_address, std::uint16_t port, OdometryConfig config = {});
  ~UdpPoseListener() override;

  std::string describe() const override;
  std::uint16_t local_port() const { return port_; }

 private:
  struct Impl;
  std::string address_;
  std::uint16_t port_ = 0;  // as bound (the chosen one for port 0)
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniprof
