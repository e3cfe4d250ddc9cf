// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The one reader of settings: sensor, scene and capture config files and URI queries.
// It walks a document by key, so every error names the full dotted key
// (`strips.laths[2].distance`), checks types and ranges once, and refuses unknown keys
// naming the key and the nearest known one. Internal to the components.
#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/frame_source.hpp"

namespace omniprof {

/// Inclusive bounds of a number; the default admits every finite value.
struct Range {
  double min = std::numeric_limits<double>::lowest();
  double max = std::numeric_limits<double>::max();
};

/// Inclusive bounds of an integer.
struct IntRange {
  std::int64_t min = std::numeric_limits<int>::min();
  std::int64_t max = std::numeric_limits<int>::max();
};

/// One value of a settings document and its full key.
class ConfigNode {
 public:
  /// Typed: JSON/YAML values. Text: a URI query, where every value is a string and
  /// "3" is a number.
  enum class Scalars { Typed, Text };

  ConfigNode(const nlohmann::json& value, std::string key, Scalars scalars = Scalars::Typed);

  /// The URI query options `options` as an object of text values.
  static nlohmann::json options_document(const SourceOptions& options);

  const std::string& key() const { return key_; }
  std::string key_of(std::string_view name) const;  ///< the full key of member `name`
  const nlohmann::json& value() const { return *value_; }

  // --- objects ---
  /// Refuses every member not in `known` (ConfigError naming it, with a suggestion). A
  /// value that is not an object passes: reading a member then names that member.
  /// `what` names a member in the message ("key", "sim: option").
  void expect_keys(const std::vector<std::string_view>& known, std::string_view what = "key") const;
  std::vector<std::string> keys() const;
  bool has(std::string_view name) const;
  std::optional<ConfigNode> find(std::string_view name) const;
  ConfigNode at(std::string_view name) const;  ///< ConfigError "missing required key"

  // --- arrays ---
  std::size_t size() const;  ///< ConfigError unless an array
  ConfigNode operator[](std::size_t index) const;

  // --- this value ---
  double number(Range range = {}) const;  ///< finite, within range
  std::int64_t integer(IntRange range = {}) const;
  bool boolean() const;
  std::string string() const;
  /// Must be one of `names`.
  std::string choice(const std::vector<std::string_view>& names) const;
  /// A string, number or boolean as text (options handed on to a source).
  std::string text() const;
  std::vector<double> numbers(std::size_t min_size = 1) const;  ///< an array of numbers
  template <std::size_t N>
  std::array<double, N> numbers_of() const {
    const auto v = numbers_exactly(N);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }

  // --- optional members: `out` keeps its value when the member is absent ---
  void read(std::string_view name, double& out, Range range = {}) const;
  void read(std::string_view name, int& out, IntRange range = {}) const;
  void read(std::string_view name, std::uint64_t& out) const;
  void read(std::string_view name, bool& out) const;
  void read(std::string_view name, std::string& out) const;
  void read(std::string_view name, std::vector<double>& out) const;

  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::vector<double> numbers_exactly(std::size_t n) const;
  const nlohmann::json& object() const;
  std::string describe() const;  ///< the value as written, for messages

  const nlohmann::json* value_;
  std::string key_;
  Scalars scalars_;
};

/// Runs `read` and puts `source` (a file name) into any ConfigError it throws, so the
/// message says where as well as which key.
[[noreturn]] void rethrow_with_source(const ConfigError& error, const std::string& source);

template <class Read>
auto with_config_source(const std::string& source, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const ConfigError& e) {
    rethrow_with_source(e, source);
  }
}

}  // namespace omniprof
