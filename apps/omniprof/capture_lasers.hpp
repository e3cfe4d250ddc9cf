#pragma once
// The lasers of `omniprof capture`: the --laser URIs opened as one group, switched on only
// while the source acquires (LaserSession), off on every way out, and every switch logged
// (host CLOCK_MONOTONIC, the clock of frames.csv's host_timestamp_ns) for lasers.json.
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "omniprof/core/frame_source.hpp"
#include "omniprof/laser/laser_group.hpp"
#include "omniprof/laser/laser_session.hpp"

namespace omniprof::cli {

class CaptureLasers {
 public:
  /// Opens every URI (open_laser, with the capture's camera as context) and reads the
  /// identities; all lasers are off afterwards.
  CaptureLasers(const std::vector<std::string>& uris, FrameSource* camera);
  ~CaptureLasers();  ///< off, if still on (an error or exception on the way out)
  CaptureLasers(const CaptureLasers&) = delete;
  CaptureLasers& operator=(const CaptureLasers&) = delete;

  /// All on; throws (with every laser off again) when one refuses.
  void start();
  /// All off at the end of acquisition; false (and error() says why) when one did not confirm.
  bool stop() noexcept;
  /// Off at once, from any thread (the signal watcher); logs `why`.
  void emergency_off(const std::string& why) noexcept;

  /// "laser ON 3/3", "laser off", "laser FAULT 1/3"... for the progress line.
  std::string progress_text();
  /// {"lasers": [...identities], "on": bool, "events": N, "off_confirmed": bool, "error"?}
  nlohmann::json json();
  /// lasers.json in the dataset: identities and every on/off event.
  void write(const std::filesystem::path& dataset);
  const std::string& error() const { return error_; }

 private:
  struct Event {
    std::int64_t host_ns = 0;
    bool on = false;
    bool confirmed = false;
    std::string why;
  };
  void log(bool on, bool confirmed, const std::string& why);

  std::vector<std::string> uris_;
  std::vector<std::string> descriptions_;
  std::vector<LaserIdentity> identities_;
  LaserGroup group_;
  std::optional<LaserSession> session_;
  std::mutex mutex_;  // events_ and the off state, shared with the signal watcher
  std::vector<Event> events_;
  bool off_confirmed_ = true;
  std::string error_;
};

}  // namespace omniprof::cli
