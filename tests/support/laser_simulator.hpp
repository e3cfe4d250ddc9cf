// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A CUBE or OBIS laser on the master side of a pseudo-terminal pair: the code
// under test opens slave_path() like a real serial port. Faults can be injected
// per command.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace omniprof::testing {

enum class LaserDialect : std::uint8_t { Cube, Obis };

class LaserSimulator {
 public:
  explicit LaserSimulator(LaserDialect dialect);
  ~LaserSimulator();
  LaserSimulator(const LaserSimulator&) = delete;
  LaserSimulator& operator=(const LaserSimulator&) = delete;

  const std::string& slave_path() const { return slave_path_; }
  bool emission() const { return emission_.load(); }
  /// Commands received, in order (without terminators).
  std::vector<std::string> commands() const;

  /// The reply to the next command containing `match` is replaced by `reply`
  /// (raw bytes, terminators included), once.
  void inject_reply(const std::string& match, const std::string& reply);
  /// The next command containing `match` gets no reply, once.
  void stay_silent_on(const std::string& match);
  void set_fault(std::uint32_t code) { fault_.store(code); }
  void set_interlock_open(bool open) { interlock_open_.store(open); }
  /// The device vanishes: the master side is closed, as when a cable is pulled.
  void vanish();

 private:
  void serve();
  std::string answer(const std::string& command);
  std::string answer_cube(const std::string& command);
  std::string answer_obis(const std::string& command);

  LaserDialect dialect_;
  int master_ = -1;
  int slave_ = -1;  // held open so the master never sees a hang-up between clients
  int stop_pipe_[2] = {-1, -1};
  std::string slave_path_;
  std::atomic<bool> emission_{false};
  std::atomic<std::uint32_t> fault_{0};
  std::atomic<bool> interlock_open_{false};
  double setpoint_mw_ = 10.0;
  bool echo_ = true;
  mutable std::mutex mutex_;
  std::vector<std::string> commands_;
  std::vector<std::pair<std::string, std::string>> injected_;
  std::vector<std::string> silent_;
  std::thread thread_;
};

}  // namespace omniprof::testing
