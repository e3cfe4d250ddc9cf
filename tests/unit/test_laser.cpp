// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <stdexcept>

#include "laser_simulator.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/laser/cube_laser.hpp"
#include "omniprof/laser/laser_group.hpp"
#include "omniprof/laser/laser_session.hpp"
#include "omniprof/laser/obis_laser.hpp"
#include "omniprof/laser/open_laser.hpp"

using namespace omniprof;
using omniprof::testing::LaserDialect;
using omniprof::testing::LaserSimulator;

namespace {

SerialLaserConfig config_for(const LaserSimulator& sim) {
  SerialLaserConfig c;
  c.line.path = sim.slave_path();
  c.timeout = std::chrono::milliseconds(300);
  return c;
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(CubeLaser, SwitchesAndReportsStatus) {
  LaserSimulator sim(LaserDialect::Cube);
  CubeLaser laser(config_for(sim));
  EXPECT_EQ(laser.identity().serial, "SIM-CUBE-0001");
  laser.set_power_mw(25.5);
  laser.set_emission(true);
  EXPECT_TRUE(sim.emission());
  const LaserStatus s = laser.status();
  EXPECT_TRUE(s.emission);
  EXPECT_DOUBLE_EQ(*s.setpoint_mw, 25.5);
  EXPECT_DOUBLE_EQ(*s.power_mw, 25.5);
  EXPECT_DOUBLE_EQ(*s.temperature_c, 25.0);
  EXPECT_FALSE(s.fault);
  EXPECT_FALSE(s.interlock_open);
  laser.set_emission(false);
  EXPECT_FALSE(sim.emission());
  // Echo and prompt were switched off before anything else.
  const auto commands = sim.commands();
  ASSERT_GE(commands.size(), 2u);
  EXPECT_EQ(commands[0], "E=0");
  EXPECT_EQ(commands[1], ">=0");
}

TEST(CubeLaser, MalformedReplyIsAClearErrorAndTheLinkRecovers) {
  LaserSimulator sim(LaserDialect::Cube);
  CubeLaser laser(config_for(sim));
  sim.inject_reply("?P", "P=lots\r\n");
  const std::string message = error_of([&] { laser.status(); });
  EXPECT_NE(message.find("malformed reply 'P=lots'"), std::string::npos) << message;
  sim.inject_reply("?F", "F=-2\r\n");
  EXPECT_NE(error_of([&] { laser.status(); }).find("not a fault code"), std::string::npos);
  sim.inject_reply("?L", "#garbage#\r\n");
  EXPECT_NE(error_of([&] { laser.status(); }).find("malformed"), std::string::npos);
  EXPECT_FALSE(laser.status().emission);
}

TEST(CubeLaser, SilentDeviceTimesOut) {
  LaserSimulator sim(LaserDialect::Cube);
  CubeLaser laser(config_for(sim));
  sim.stay_silent_on("?L");
  const std::string message = error_of([&] { laser.status(); });
  EXPECT_NE(message.find("no reply to '?L' within 300 ms"), std::string::npos) << message;
}

TEST(CubeLaser, NothingAnsweringAtOpenIsADeviceError) {
  LaserSimulator sim(LaserDialect::Cube);
  sim.stay_silent_on("?HID");
  EXPECT_THROW(CubeLaser laser(config_for(sim)), DeviceError);
}

TEST(CubeLaser, RefusesToSwitchOnWithAFaultOrOpenInterlock) {
  LaserSimulator sim(LaserDialect::Cube);
  CubeLaser laser(config_for(sim));
  sim.set_fault(7);
  EXPECT_TRUE(laser.status().fault);
  EXPECT_EQ(laser.status().fault_code, 7u);
  EXPECT_NE(error_of([&] { laser.set_emission(true); }).find("fault code 7"), std::string::npos);
  EXPECT_FALSE(sim.emission());
  sim.set_fault(0);
  sim.set_interlock_open(true);
  EXPECT_NE(error_of([&] { laser.set_emission(true); }).find("interlock open"), std::string::npos);
  EXPECT_FALSE(sim.emission());
}

TEST(CubeLaser, VanishedDeviceIsDeviceLost) {
  LaserSimulator sim(LaserDialect::Cube);
  CubeLaser laser(config_for(sim));
  sim.vanish();
  EXPECT_THROW(laser.status(), DeviceLostError);
  EXPECT_FALSE(laser.switch_off());
}

TEST(ObisLaser, SwitchesAndReportsStatus) {
  LaserSimulator sim(LaserDialect::Obis);
  ObisLaser laser(config_for(sim));
  const LaserIdentity id = laser.identity();
  EXPECT_EQ(id.model, "OBIS 405nm 100mW");
  EXPECT_EQ(id.firmware, "V1.0.1");
  EXPECT_EQ(id.serial, "SIM-OBIS-0002");
  laser.set_power_mw(40);
  laser.set_emission(true);
  EXPECT_TRUE(sim.emission());
  const LaserStatus s = laser.status();
  EXPECT_TRUE(s.emission);
  EXPECT_NEAR(*s.power_mw, 40.0, 1e-6);
  EXPECT_NEAR(*s.setpoint_mw, 40.0, 1e-6);
  EXPECT_DOUBLE_EQ(*s.temperature_c, 24.8);
  laser.set_emission(false);
  EXPECT_FALSE(sim.emission());
}

TEST(ObisLaser, ErrReplyIsADeviceErrorNamingTheCode) {
  LaserSimulator sim(LaserDialect::Obis);
  ObisLaser laser(config_for(sim));
  sim.inject_reply("SOUR:POW:LEV:IMM:AMPL ", "ERR-350\r\n");
  const std::string message = error_of([&] { laser.set_power_mw(500); });
  EXPECT_NE(message.find("ERR-350"), std::string::npos) << message;
  laser.set_power_mw(5);  // the link is still in step
}

TEST(ObisLaser, MalformedReplyIsAClearError) {
  LaserSimulator sim(LaserDialect::Obis);
  ObisLaser laser(config_for(sim));
  sim.inject_reply("SYST:STAT?", "banana\r\nOK\r\n");
  EXPECT_NE(error_of([&] { laser.status(); }).find("not a hex word"), std::string::npos);
  sim.inject_reply("SOUR:AM:STAT?", "ON\r\nNOT-OK\r\n");
  EXPECT_NE(error_of([&] { laser.status(); }).find("where OK belongs"), std::string::npos);
  EXPECT_FALSE(laser.status().emission);
}

TEST(ObisLaser, FaultBitsBlockEmission) {
  LaserSimulator sim(LaserDialect::Obis);
  ObisLaser laser(config_for(sim));
  sim.set_fault(0x00000020);
  const LaserStatus s = laser.status();
  EXPECT_TRUE(s.fault);
  EXPECT_EQ(s.fault_code, 0x20u);
  EXPECT_NE(error_of([&] { laser.set_emission(true); }).find("fault word 00000020"), std::string::npos);
  EXPECT_FALSE(sim.emission());
  sim.set_fault(0);
  sim.set_interlock_open(true);
  EXPECT_TRUE(laser.status().interlock_open);
  EXPECT_THROW(laser.set_emission(true), DeviceError);
  EXPECT_FALSE(sim.emission());
}

TEST(ObisLaser, TimeoutAndVanish) {
  LaserSimulator sim(LaserDialect::Obis);
  ObisLaser laser(config_for(sim));
  sim.stay_silent_on("SOUR:AM:STAT?");
  EXPECT_NE(error_of([&] { laser.status(); }).find("no reply"), std::string::npos);
  sim.vanish();
  EXPECT_THROW(laser.set_emission(false), DeviceLostError);
}

TEST(LaserGroup, AllOnOrNone) {
  LaserSimulator a(LaserDialect::Cube), b(LaserDialect::Obis), c(LaserDialect::Cube);
  LaserGroup group;
  group.add(std::make_unique<CubeLaser>(config_for(a)));
  group.add(std::make_unique<ObisLaser>(config_for(b)));
  group.add(std::make_unique<CubeLaser>(config_for(c)));
  group.set_power_mw(10);
  group.set_emission(true);
  EXPECT_TRUE(a.emission() && b.emission() && c.emission());
  const LaserStatus s = group.status();
  EXPECT_TRUE(s.emission);
  EXPECT_NEAR(*s.power_mw, 30.0, 1e-6);
  EXPECT_DOUBLE_EQ(*s.temperature_c, 25.0);
  EXPECT_EQ(group.member_status().size(), 3u);
  group.set_emission(false);
  EXPECT_FALSE(a.emission() || b.emission() || c.emission());

  c.set_fault(3);
  const std::string message = error_of([&] { group.set_emission(true); });
  EXPECT_NE(message.find("cube:" + c.slave_path()), std::string::npos) << message;
  EXPECT_FALSE(a.emission() || b.emission() || c.emission());
}

TEST(LaserSession, OffOnEveryWayOut) {
  LaserSimulator sim(LaserDialect::Cube);
  CubeLaser laser(config_for(sim));
  {
    LaserSession session(laser);
    EXPECT_TRUE(sim.emission());
  }
  EXPECT_FALSE(sim.emission());
  try {
    LaserSession session(laser);
    EXPECT_TRUE(sim.emission());
    throw std::runtime_error("acquisition error");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(sim.emission());
  LaserSession session(laser);
  session.stop();
  EXPECT_FALSE(sim.emission());
  EXPECT_FALSE(session.active());
}

TEST(LaserSession, FailedSwitchOnLeavesTheLaserOff) {
  LaserSimulator sim(LaserDialect::Cube);
  CubeLaser laser(config_for(sim));
  sim.stay_silent_on("L=1");
  EXPECT_THROW(LaserSession session(laser), DeviceError);
  EXPECT_FALSE(sim.emission());
  EXPECT_EQ(sim.commands().back(), "?L");
}

TEST(OpenLaser, Uris) {
  LaserSimulator sim(LaserDialect::Obis);
  auto laser = open_laser("serial:" + sim.slave_path() + "?protocol=obis&power_mw=12&timeout_ms=500");
  EXPECT_EQ(laser->describe(), "obis:" + sim.slave_path());
  EXPECT_NEAR(*laser->status().setpoint_mw, 12.0, 1e-9);
  EXPECT_THROW(open_laser("serial:" + sim.slave_path() + "?protocol=laserjet"), ConfigError);
  EXPECT_THROW(open_laser("serial:" + sim.slave_path() + "?protocol=cube&baud=fast"), ConfigError);
  const std::string typo =
      error_of([&] { open_laser("serial:" + sim.slave_path() + "?protocol=obis&power=12"); });
  EXPECT_NE(typo.find("laser.power"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean 'laser.power_mw'"), std::string::npos) << typo;
  EXPECT_THROW(open_laser("usb:fffe:fffd?lines=1"), ConfigError);
  EXPECT_THROW(open_laser("warp:drive"), ConfigError);
  EXPECT_THROW(open_laser("no-scheme"), ConfigError);
  EXPECT_THROW(open_laser("usb:12345"), ConfigError);
  EXPECT_THROW(open_laser("serial:/dev/does-not-exist?protocol=cube"), DeviceError);
}

TEST(OpenLaser, AbsentUsbBoardIsAClearDeviceError) {
  const std::string message = error_of([] { open_laser("usb:fffe:fffd?line=1"); });
  EXPECT_NE(message.find("fffe:fffd"), std::string::npos) << message;
  EXPECT_NE(message.find("not found"), std::string::npos) << message;
}
