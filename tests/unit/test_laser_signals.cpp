// SPDX-License-Identifier: BSD-3-Clause
// Every way an acquisition process ends leaves the laser off: a real child
// process against the simulated laser, ended by SIGINT, SIGTERM, an exception
// and a normal stop.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <string>

#include "laser_simulator.hpp"

extern char** environ;

using omniprof::testing::LaserDialect;
using omniprof::testing::LaserSimulator;

namespace {

struct Child {
  pid_t pid = -1;
  int out = -1;
};

Child spawn_child(const std::string& uri, const std::string& mode) {
  std::array<int, 2> fds{};
  EXPECT_EQ(::pipe(fds.data()), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  std::string program = LASER_SESSION_CHILD;
  std::array<char*, 4> argv{program.data(), const_cast<char*>(uri.c_str()), const_cast<char*>(mode.c_str()),
                            nullptr};
  Child child;
  EXPECT_EQ(posix_spawn(&child.pid, program.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  child.out = fds[0];
  return child;
}

// Blocks until the child printed its line (the laser is on) or exited.
std::string read_line(int fd) {
  std::string line;
  char c = 0;
  while (::read(fd, &c, 1) == 1 && c != '\n') line += c;
  return line;
}

int wait_exit(const Child& child) {
  int status = 0;
  EXPECT_EQ(::waitpid(child.pid, &status, 0), child.pid);
  ::close(child.out);
  EXPECT_TRUE(WIFEXITED(status)) << "child did not exit normally, status " << status;
  return WEXITSTATUS(status);
}

void expect_switched_on_then_off(const LaserSimulator& sim) {
  const auto commands = sim.commands();
  const auto on = std::find(commands.begin(), commands.end(), "L=1");
  ASSERT_NE(on, commands.end());
  EXPECT_NE(std::find(on, commands.end(), "L=0"), commands.end());
  EXPECT_FALSE(sim.emission());
}

class LaserExitPath : public ::testing::TestWithParam<int> {};

}  // namespace

TEST_P(LaserExitPath, SignalSwitchesTheLaserOff) {
  LaserSimulator sim(LaserDialect::Cube);
  const Child child = spawn_child("serial:" + sim.slave_path() + "?protocol=cube", "signal");
  ASSERT_EQ(read_line(child.out), "on");
  EXPECT_TRUE(sim.emission());
  ASSERT_EQ(::kill(child.pid, GetParam()), 0);
  EXPECT_EQ(wait_exit(child), 128 + GetParam());
  expect_switched_on_then_off(sim);
}

INSTANTIATE_TEST_SUITE_P(Signals, LaserExitPath, ::testing::Values(SIGINT, SIGTERM));

TEST(LaserExitPaths, ExceptionSwitchesTheLaserOff) {
  LaserSimulator sim(LaserDialect::Cube);
  const Child child = spawn_child("serial:" + sim.slave_path() + "?protocol=cube", "throw");
  EXPECT_EQ(read_line(child.out), "on");
  EXPECT_EQ(wait_exit(child), 3);
  expect_switched_on_then_off(sim);
}

TEST(LaserExitPaths, NormalStopSwitchesTheLaserOff) {
  LaserSimulator sim(LaserDialect::Cube);
  const Child child = spawn_child("serial:" + sim.slave_path() + "?protocol=cube", "normal");
  EXPECT_EQ(read_line(child.out), "on");
  EXPECT_EQ(wait_exit(child), 0);
  expect_switched_on_then_off(sim);
}
