// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `capture --serve`: the live view fed from the capture's processing thread and progress
// (the Instrument's progress report calls status()).
#include <optional>
#include <string>

#include "omniprof/acquisition/capture_session.hpp"
#include "omniprof/acquisition/instrument_health.hpp"
#include "omniprof/live/live_publisher.hpp"

namespace omniprof::cli {

class CaptureLive {
 public:
  /// Listens on `listen` ([ADDR:]PORT); throws IoError when the port cannot be had.
  CaptureLive(const std::string& listen, const SensorConfig& sensor);
  /// Hooks into `o`: its profile_ready.
  void attach(CaptureOptions& o);
  /// The capture's progress, for the page's status line.
  void status(const InstrumentHealth& h);
  std::string url() const;

 private:
  LiveServer server_;
  LivePublisher publisher_;
  std::filesystem::path output_;
  CaptureStats last_;
};

}  // namespace omniprof::cli
