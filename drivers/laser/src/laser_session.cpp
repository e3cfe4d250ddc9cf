// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/laser_session.hpp"

namespace omniprof {

LaserSession::LaserSession(LaserController& laser) : laser_(laser) {
  try {
    laser_.set_emission(true);
  } catch (...) {
    laser_.switch_off();
    throw;
  }
  active_ = true;
}

LaserSession::~LaserSession() {
  if (active_) laser_.switch_off();
}

void LaserSession::stop() {
  if (!active_) return;
  active_ = false;
  try {
    laser_.set_emission(false);
  } catch (...) {
    laser_.switch_off();  // one more best-effort attempt before reporting the failure
    throw;
  }
}

}  // namespace omniprof
