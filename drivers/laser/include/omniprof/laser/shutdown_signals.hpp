// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// SIGINT, SIGTERM and SIGHUP turned into an orderly stop. The signal handler only writes
// one byte to a pipe (async-signal-safe); a watcher thread then runs the action
// (switching the lasers off) with the normal, locked, time-limited device code,
// and the acquisition loop sees stop_requested() and winds down.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace omniprof {

class ShutdownSignals {
 public:
  /// Installs the handlers; `action` runs on the watcher thread, once, for the
  /// first signal. Only one instance may exist at a time (ConfigError otherwise).
  explicit ShutdownSignals(std::function<void(int signal)> action);
  ~ShutdownSignals();  ///< restores the previous handlers
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;

  /// True once a signal arrived and its action has finished.
  bool stop_requested() const noexcept { return stopped_.load(); }
  /// The signal that arrived, 0 if none.
  int signal() const noexcept { return signal_.load(); }
  /// "SIGINT", "SIGTERM", "SIGHUP": for messages and stop reasons.
  static std::string name(int signal);
  /// Waits until stop_requested() or the timeout; returns stop_requested().
  bool wait_for(std::chrono::milliseconds timeout);

 private:
  void watch();

  std::function<void(int)> action_;
  int pipe_[2] = {-1, -1};
  std::atomic<bool> stopped_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread watcher_;
};

}  // namespace omniprof
