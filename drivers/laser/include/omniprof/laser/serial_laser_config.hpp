// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the serial laser backends (CUBE, OBIS) share.
#include <chrono>

#include "omniprof/serial/serial_line.hpp"

namespace omniprof {

struct SerialLaserConfig {
  SerialLineConfig line;                    ///< path, baud, framing
  std::chrono::milliseconds timeout{1000};  ///< per reply; a silent device fails after this
};

}  // namespace omniprof
