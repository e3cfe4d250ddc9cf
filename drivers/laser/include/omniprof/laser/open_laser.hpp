// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Lasers by URI, as the command line names them:
//   serial:/dev/ttyUSB0?protocol=cube|obis[&baud=19200&parity=none&stop_bits=1&flow=none&timeout_ms=1000&power_mw=P]
//   usb:VID:PID[?serial=S&line=0&interlock=1]
// Further schemes (camera-line: from drivers/aravis) are registered by the
// libraries that implement them.
#include <functional>
#include <memory>
#include <string>

#include "omniprof/core/uri.hpp"
#include "omniprof/laser/laser_controller.hpp"

namespace omniprof {

class FrameSource;

/// What a backend may need besides its URI: the camera whose output line drives
/// a laser (camera-line:), null when there is none.
struct LaserContext {
  FrameSource* camera = nullptr;
};

using LaserFactory =
    std::function<std::unique_ptr<LaserController>(const Uri& uri, const LaserContext& context)>;

/// Makes `scheme:` openable by open_laser(); returns true (for static registration).
bool register_laser_scheme(const std::string& scheme, LaserFactory factory);

/// Opens one laser; ConfigError for a bad URI or option, DeviceError from the device.
std::unique_ptr<LaserController> open_laser(const std::string& uri, const LaserContext& context = {});

}  // namespace omniprof
