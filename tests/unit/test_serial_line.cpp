// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/serial/serial_line.hpp"

using namespace omniprof;
using namespace std::chrono_literals;

namespace {

// The far end of a serial line, driven directly by the test.
struct Pty {
  int master = -1;
  int slave = -1;
  std::string path;
  Pty() {
    termios raw{};
    cfmakeraw(&raw);
    std::array<char, 128> name{};
    EXPECT_EQ(::openpty(&master, &slave, name.data(), &raw, nullptr), 0);
    path = name.data();
  }
  ~Pty() {
    if (master >= 0) ::close(master);
    ::close(slave);
  }
  void send(const std::string& bytes) const {
    EXPECT_EQ(::write(master, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  }
  std::string receive() const {
    std::array<char, 256> buf{};
    const auto n = ::read(master, buf.data(), buf.size());
    return n > 0 ? std::string(buf.data(), static_cast<std::size_t>(n)) : std::string();
  }
};

SerialLineConfig config(const Pty& pty) {
  SerialLineConfig c;
  c.path = pty.path;
  c.baud = 115200;
  c.max_line = 16;
  return c;
}

}  // namespace

TEST(SerialLine, SplitsOnAnyLineEndAndSkipsEmptyLines) {
  Pty pty;
  SerialLine line(config(pty));
  pty.send("one\r\ntwo\n\r\nthree\rfou");
  EXPECT_EQ(line.read_line(1s).text, "one");
  EXPECT_EQ(line.read_line(1s).text, "two");
  EXPECT_EQ(line.read_line(1s).text, "three");
  EXPECT_EQ(line.read_line(50ms).status, LineStatus::Timeout);  // "fou" is not a line yet
  pty.send("r\n");
  EXPECT_EQ(line.read_line(1s).text, "four");
}

TEST(SerialLine, WritesReachTheDevice) {
  Pty pty;
  SerialLine line(config(pty));
  line.write("?HID\r", 1s);
  EXPECT_EQ(pty.receive(), "?HID\r");
}

TEST(SerialLine, OversizedLineIsReportedOnceAndDropped) {
  Pty pty;
  SerialLine line(config(pty));
  pty.send(std::string(40, 'x') + "\nok\n");
  EXPECT_EQ(line.read_line(1s).status, LineStatus::Oversized);
  const LineResult next = line.read_line(1s);
  EXPECT_EQ(next.status, LineStatus::Line);
  EXPECT_EQ(next.text, "ok");
}

TEST(SerialLine, ClosedFarEndIsDeviceLost) {
  Pty pty;
  SerialLine line(config(pty));
  ::close(pty.master);
  pty.master = -1;
  EXPECT_THROW(line.read_line(1s), DeviceLostError);
}

TEST(SerialLine, MissingPortAndBadFramingAreClearErrors) {
  SerialLineConfig c;
  c.path = "/dev/no-such-tty";
  try {
    SerialLine line(c);
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/no-such-tty"), std::string::npos);
  }
  Pty pty;
  SerialLineConfig bad = config(pty);
  bad.stop_bits = 3;
  EXPECT_THROW(SerialLine line(bad), ConfigError);
  SerialLineConfig not_tty;
  not_tty.path = "/dev/null";
  EXPECT_THROW(SerialLine line(not_tty), DeviceError);
}
