// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Private: the small CSV reader behind frames.csv and odometry.csv. Errors name
// the file and the 1-based line.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "omniprof/core/errors.hpp"

namespace omniprof::detail {

class CsvReader {
 public:
  explicit CsvReader(const std::filesystem::path& path);

  /// The next non-empty, non-comment line split at commas (fields trimmed);
  /// false at the end of the file.
  bool next(std::vector<std::string_view>& fields);
  int line() const { return line_; }
  const std::filesystem::path& path() const { return path_; }

  [[noreturn]] void fail(const std::string& message) const;
  std::int64_t integer(std::string_view field, std::string_view column) const;
  double number(std::string_view field, std::string_view column) const;  ///< finite only

 private:
  std::filesystem::path path_;
  std::string text_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

}  // namespace omniprof::detail
