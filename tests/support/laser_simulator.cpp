// SPDX-License-Identifier: BSD-3-Clause
#include "laser_simulator.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <stdexcept>

namespace omniprof::testing {

LaserSimulator::LaserSimulator(LaserDialect dialect) : dialect_(dialect) {
  termios raw{};
  cfmakeraw(&raw);
  std::array<char, 128> name{};
  if (::openpty(&master_, &slave_, name.data(), &raw, nullptr) != 0)
    throw std::runtime_error("openpty failed");
  slave_path_ = name.data();
  if (::pipe(stop_pipe_) != 0) throw std::runtime_error("pipe failed");
  thread_ = std::thread([this] { serve(); });
}

LaserSimulator::~LaserSimulator() {
  [[maybe_unused]] const auto n = ::write(stop_pipe_[1], "x", 1);
  thread_.join();
  if (master_ >= 0) ::close(master_);
  ::close(slave_);
  ::close(stop_pipe_[0]);
  ::close(stop_pipe_[1]);
}

std::vector<std::string> LaserSimulator::commands() const {
  const std::lock_guard lock(mutex_);
  return commands_;
}

void LaserSimulator::inject_reply(const std::string& match, const std::string& reply) {
  const std::lock_guard lock(mutex_);
  injected_.emplace_back(match, reply);
}

void LaserSimulator::stay_silent_on(const std::string& match) {
  const std::lock_guard lock(mutex_);
  silent_.push_back(match);
}

void LaserSimulator::vanish() {
  // The serving thread owns the master; ask it to close it and stop.
  [[maybe_unused]] const auto n = ::write(stop_pipe_[1], "v", 1);
  thread_.join();
  thread_ = std::thread([] {});
}

void LaserSimulator::serve() {
  std::string pending;
  for (;;) {
    std::array<pollfd, 2> fds{pollfd{master_, POLLIN, 0}, pollfd{stop_pipe_[0], POLLIN, 0}};
    if (::poll(fds.data(), fds.size(), -1) < 0) continue;
    if (fds[1].revents != 0) {
      char why = 0;
      [[maybe_unused]] const auto n = ::read(stop_pipe_[0], &why, 1);
      if (why == 'v') {
        ::close(master_);
        master_ = -1;
      }
      return;
    }
    std::array<char, 256> chunk{};
    const auto n = ::read(master_, chunk.data(), chunk.size());
    if (n <= 0) continue;
    pending.append(chunk.data(), static_cast<std::size_t>(n));
    for (;;) {
      const auto end = pending.find_first_of("\r\n");
      if (end == std::string::npos) break;
      const std::string command = pending.substr(0, end);
      pending.erase(0, end + 1);
      if (command.empty()) continue;
      const std::string reply = answer(command);
      if (!reply.empty()) [[maybe_unused]]
        const auto w = ::write(master_, reply.data(), reply.size());
    }
  }
}

std::string LaserSimulator::answer(const std::string& command) {
  {
    const std::lock_guard lock(mutex_);
    commands_.push_back(command);
    for (auto it = silent_.begin(); it != silent_.end(); ++it) {
      if (command.find(*it) != std::string::npos) {
        silent_.erase(it);
        return {};
      }
    }
    for (auto it = injected_.begin(); it != injected_.end(); ++it) {
      if (command.find(it->first) != std::string::npos) {
        std::string reply = it->second;
        injected_.erase(it);
        return reply;
      }
    }
  }
  return dialect_ == LaserDialect::Cube ? answer_cube(command) : answer_obis(command);
}

std::string LaserSimulator::answer_cube(const std::string& command) {
  const std::string echo = echo_ ? command + "\r\n" : "";
  auto value = [&](const std::string& token, const std::string& v) {
    return echo + token + "=" + v + "\r\n";
  };
  auto number = [](double v) {
    std::array<char, 32> text{};
    std::snprintf(text.data(), text.size(), "%.2f", v);
    return std::string(text.data());
  };
  if (command == "E=0") {
    echo_ = false;
    return echo + command + "\r\n";
  }
  if (command == "?HID") return value("HID", "SIM-CUBE-0001");
  if (command == "?L") return value("L", emission_ ? "1" : "0");
  if (command == "?P") return value("P", number(emission_ ? setpoint_mw_ : 0.0));
  if (command == "?SP") return value("SP", number(setpoint_mw_));
  if (command == "?F") return value("F", std::to_string(fault_.load()));
  if (command == "?INT") return value("INT", interlock_open_ ? "0" : "1");
  if (command == "?BT") return value("BT", "25.00");
  if (command == "L=1" || command == "L=0") {
    emission_ = command == "L=1";
    return echo + command + "\r\n";
  }
  if (command.rfind("P=", 0) == 0) {
    setpoint_mw_ = std::stod(command.substr(2));
    return echo + command + "\r\n";
  }
  if (command == ">=0") return echo + command + "\r\n";
  return echo + "Invalid Command\r\n";
}

std::string LaserSimulator::answer_obis(const std::string& command) {
  const std::string ok = "OK\r\n";
  auto value = [&](const std::string& v) { return v + "\r\n" + ok; };
  auto hex = [](std::uint32_t v) {
    std::array<char, 16> text{};
    std::snprintf(text.data(), text.size(), "%08X", v);
    return std::string(text.data());
  };
  if (command == "*IDN?") return value("Coherent, Inc - OBIS 405nm 100mW - V1.0.1 - Dec 14 2010");
  if (command == "SYST:INF:SNUM?") return value("SIM-OBIS-0002");
  if (command == "SYST:COMM:HAND ON" || command == "SYST:COMM:PROM OFF") return ok;
  if (command == "SOUR:AM:STAT ON" || command == "SOUR:AM:STAT OFF") {
    emission_ = command == "SOUR:AM:STAT ON";
    return ok;
  }
  if (command == "SOUR:AM:STAT?") return value(emission_ ? "ON" : "OFF");
  if (command.rfind("SOUR:POW:LEV:IMM:AMPL ", 0) == 0) {
    setpoint_mw_ = std::stod(command.substr(22)) * 1e3;
    return ok;
  }
  if (command == "SOUR:POW:LEV:IMM:AMPL?") return value(std::to_string(setpoint_mw_ * 1e-3));
  if (command == "SOUR:POW:LEV?") return value(std::to_string(emission_ ? setpoint_mw_ * 1e-3 : 0.0));
  if (command == "SYST:STAT?") {
    std::uint32_t word = 0x08000000;
    if (fault_ != 0) word |= 0x1;
    if (emission_) word |= 0x2;
    if (interlock_open_) word |= 0x04000000;
    return value(hex(word));
  }
  if (command == "SYST:FAUL?") return value(hex(fault_.load()));
  if (command == "SOUR:TEMP:BAS?") return value("24.80C");
  return "ERR-100\r\n";
}

}  // namespace omniprof::testing
