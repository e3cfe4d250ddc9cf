// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Odometry links by URI, as the command line names them (docs/odometry.md):
//   tcp://HOST:PORT        client, reconnecting
//   udp://[ADDRESS]:PORT   listener, ADDRESS defaults to 127.0.0.1
//   serial:/dev/ttyUSB1?mm_per_tick=0.05[&baud=115200&axis=x|y|z|-x|-y|-z]
//   csv:FILE               odometry.csv, host clock
// Options for all: format=line|binary, clock=estimate|host, sync_ms=T_s,
// max_gap_ms, capacity.
#include <memory>
#include <string>

#include "omniprof/odometry/odometry_source.hpp"

namespace omniprof {

/// ConfigError naming the option for a bad URI; DeviceError/IoError from opening.
std::unique_ptr<OdometrySource> open_odometry(const std::string& uri, OdometryConfig config = {});

}  // namespace omniprof
