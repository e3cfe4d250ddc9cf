// SPDX-License-Identifier: BSD-3-Clause
// The acquisition side of the laser exit-path tests, run as its own process so
// that a real SIGINT/SIGTERM can be delivered: opens a laser, switches it on
// inside a LaserSession and then ends the way argv[3] says.
#include <cstdio>
#include <stdexcept>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/laser/laser_session.hpp"
#include "omniprof/laser/open_laser.hpp"
#include "omniprof/laser/shutdown_signals.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: laser_session_child LASER_URI signal|throw|normal\n");
    return 2;
  }
  const std::string mode = argv[2];
  try {
    auto laser = omniprof::open_laser(argv[1]);
    omniprof::ShutdownSignals signals([&](int) { laser->switch_off(); });
    omniprof::LaserSession session(*laser);
    std::printf("on\n");
    std::fflush(stdout);
    if (mode == "throw") throw std::runtime_error("acquisition failed");
    if (mode == "signal") {
      if (!signals.wait_for(std::chrono::seconds(60))) return 1;
      return 128 + signals.signal();
    }
    session.stop();
    return 0;
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  }
}
