// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/shutdown_signals.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <csignal>
#include <cstring>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

std::atomic<int> g_write_fd{-1};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};
struct sigaction g_previous_hup {};

extern "C" void on_shutdown_signal(int signal) {
  const int saved_errno = errno;
  const int fd = g_write_fd.load();
  if (fd >= 0) {
    const auto byte = static_cast<unsigned char>(signal);
    [[maybe_unused]] const auto n = ::write(fd, &byte, 1);
  }
  errno = saved_errno;
}

}  // namespace

ShutdownSignals::ShutdownSignals(std::function<void(int)> action) : action_(std::move(action)) {
  if (::pipe2(pipe_, O_CLOEXEC | O_NONBLOCK) != 0) throw Error(std::string("pipe: ") + std::strerror(errno));
  int expected = -1;
  if (!g_write_fd.compare_exchange_strong(expected, pipe_[1])) {
    ::close(pipe_[0]);
    ::close(pipe_[1]);
    throw ConfigError("signals", "a ShutdownSignals instance already exists");
  }
  watcher_ = std::thread([this] { watch(); });
  struct sigaction sa {};
  sa.sa_handler = on_shutdown_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &g_previous_int);
  ::sigaction(SIGTERM, &sa, &g_previous_term);
  ::sigaction(SIGHUP, &sa, &g_previous_hup);  // the terminal closed
}

ShutdownSignals::~ShutdownSignals() {
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
  ::sigaction(SIGHUP, &g_previous_hup, nullptr);
  g_write_fd.store(-1);
  ::close(pipe_[1]);  // the watcher sees end of file and returns
  watcher_.join();
  ::close(pipe_[0]);
}

void ShutdownSignals::watch() {
  for (;;) {
    pollfd p{pipe_[0], POLLIN, 0};
    if (::poll(&p, 1, -1) < 0) {
      if (errno == EINTR) continue;
      return;
    }
    unsigned char byte = 0;
    const auto n = ::read(pipe_[0], &byte, 1);
    if (n == 0) return;  // destructor closed the write end
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return;
    }
    if (signal_.load() != 0) continue;  // the action runs once
    signal_.store(byte);
    try {
      if (action_) action_(byte);
    } catch (...) {
      // The action is best effort (switch_off() reports by its result); the stop
      // must be signalled regardless.
    }
    {
      const std::lock_guard lock(mutex_);
      stopped_.store(true);
    }
    changed_.notify_all();
  }
}

std::string ShutdownSignals::name(int signal) {
  const char* abbreviation = ::sigabbrev_np(signal);
  return abbreviation != nullptr ? std::string("SIG") + abbreviation : "signal " + std::to_string(signal);
}

bool ShutdownSignals::wait_for(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [this] { return stopped_.load(); });
}

}  // namespace omniprof
