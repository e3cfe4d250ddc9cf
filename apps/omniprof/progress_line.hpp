// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The progress line of the long-running subcommands (process, simulate): one line on a
// terminal's stderr, redrawn in place a few times a second.
#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace omniprof::cli {

class ProgressLine {
 public:
  /// Redraws the line with `text()` at most four times a second and always for the last
  /// step (`done == total`), which ends the line.
  template <class Text>
  void update(std::uint64_t done, std::uint64_t total, Text&& text) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const std::string line = text();
    fmt::print(stderr, "\r{}   {}", line, done == total ? "\n" : "");
    std::fflush(stderr);
  }

 private:
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace omniprof::cli
