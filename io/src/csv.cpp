// SPDX-License-Identifier: BSD-3-Clause
#include "csv.hpp"

#include "omniprof/io/atomic_file.hpp"

namespace omniprof::detail {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

CsvReader::CsvReader(const std::filesystem::path& path) : path_(path), text_(read_text_file(path)) {}

bool CsvReader::next(std::vector<std::string_view>& fields) {
  while (pos_ < text_.size()) {
    const auto end = text_.find('\n', pos_);
    const std::string_view row =
        trim(std::string_view(text_).substr(pos_, end == std::string::npos ? std::string::npos : end - pos_));
    pos_ = end == std::string::npos ? text_.size() : end + 1;
    ++line_;
    if (row.empty() || row.front() == '#') continue;
    fields.clear();
    std::size_t start = 0;
    while (true) {
      const auto comma = row.find(',', start);
      fields.push_back(
          trim(row.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return true;
  }
  return false;
}

void CsvReader::fail(const std::string& message) const {
  throw FormatError(path_.string() + ":" + std::to_string(line_) + ": " + message);
}

std::int64_t CsvReader::integer(std::string_view field, std::string_view column) const {
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec == std::errc::result_out_of_range && end == field.data() + field.size()) {
    fail(std::string(column) + " " + std::string(field) + " is out of range (a 64-bit integer)");
  }
  if (ec != std::errc() || end != field.data() + field.size() || field.empty()) {
    fail(std::string(column) + " '" + std::string(field) + "' is not an integer");
  }
  return value;
}

double CsvReader::number(std::string_view field, std::string_view column) const {
  double value = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size() || field.empty()) {
    fail(std::string(column) + " '" + std::string(field) + "' is not a number");
  }
  if (!std::isfinite(value)) fail(std::string(column) + " is not finite (" + std::string(field) + ")");
  return value;
}

}  // namespace omniprof::detail
