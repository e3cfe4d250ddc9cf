// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A line-oriented serial port (RS-232, USB-serial, a pseudo-terminal) whose every
// read and write has a deadline, so a silent or unplugged device never hangs
// the caller.
#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace omniprof {

enum class Parity : std::uint8_t { None, Odd, Even };
enum class FlowControl : std::uint8_t { None, Software, Hardware };

struct SerialLineConfig {
  std::string path;  ///< /dev/ttyUSB0, /dev/pts/3
  unsigned baud = 9600;
  unsigned data_bits = 8;
  Parity parity = Parity::None;
  unsigned stop_bits = 1;  ///< 1 or 2
  FlowControl flow = FlowControl::None;
  std::size_t max_line = 1024;  ///< longer lines are discarded and reported
};

/// What read_line() found.
enum class LineStatus : std::uint8_t {
  Line,       ///< `text` holds one line without its terminator
  Timeout,    ///< nothing complete within the deadline
  Oversized,  ///< a line longer than max_line arrived and was dropped
};

struct LineResult {
  LineStatus status = LineStatus::Timeout;
  std::string text;
};

class SerialLine {
 public:
  /// Opens and configures the port; throws DeviceError (missing, busy, not a tty).
  explicit SerialLine(SerialLineConfig config);
  ~SerialLine();
  SerialLine(const SerialLine&) = delete;
  SerialLine& operator=(const SerialLine&) = delete;

  /// Writes all of `bytes`; throws DeviceError on timeout, DeviceLostError when
  /// the device went away.
  void write(std::string_view bytes, std::chrono::milliseconds timeout);
  /// Next line ended by CR, LF or CRLF (empty lines are skipped); throws
  /// DeviceLostError when the device went away.
  LineResult read_line(std::chrono::milliseconds timeout);
  /// Drops whatever the device sent that nobody read (greetings, stale replies).
  void discard_input();
  const SerialLineConfig& config() const { return config_; }

 private:
  struct Impl;
  SerialLineConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace omniprof
