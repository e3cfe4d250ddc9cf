// SPDX-License-Identifier: BSD-3-Clause
#include "config_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "known_names.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

std::string range_text(double min, double max, bool is_int) {
  const bool low =
      is_int ? min > std::numeric_limits<int>::min() : min > std::numeric_limits<double>::lowest();
  const bool high = is_int ? max < std::numeric_limits<int>::max() : max < std::numeric_limits<double>::max();
  if (low && high) return fmt::format("between {} and {}", min, max);
  if (low) return fmt::format("at least {}", min);
  if (high) return fmt::format("at most {}", max);
  return is_int ? fmt::format("between {} and {}", min, max) : "finite";
}

// Strict text to number: the whole string, nothing else.
std::optional<double> parse_number(const std::string& text) {
  if (text.empty() || text.find_first_of(" \t\r\n") != std::string::npos) return std::nullopt;
  char* stop = nullptr;
  const double value = std::strtod(text.c_str(), &stop);
  if (stop != text.c_str() + text.size()) return std::nullopt;
  return value;
}

std::string join(const std::vector<std::string_view>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

}  // namespace

ConfigNode::ConfigNode(const json& value, std::string key, Scalars scalars)
    : value_(&value), key_(std::move(key)), scalars_(scalars) {}

json ConfigNode::options_document(const SourceOptions& options) {
  json doc = json::object();
  for (const auto& [k, v] : options) doc[k] = v;
  return doc;
}

std::string ConfigNode::key_of(std::string_view name) const {
  return key_.empty() ? std::string(name) : key_ + "." + std::string(name);
}

void ConfigNode::fail(const std::string& message) const { throw ConfigError(key_, message); }

std::string ConfigNode::describe() const {
  if (scalars_ != Scalars::Text || !value_->is_string()) {
    return value_->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  std::string quoted = "'";  // built piecewise: GCC 12 warns falsely on "'" + string&&
  quoted += value_->get<std::string>();
  quoted += '\'';
  return quoted;
}

const json& ConfigNode::object() const {
  if (!value_->is_object()) fail(fmt::format("expected an object of keys, got {}", describe()));
  return *value_;
}

void ConfigNode::expect_keys(const std::vector<std::string_view>& known, std::string_view what) const {
  if (!value_->is_object()) return;
  for (const auto& [name, value] : value_->items()) {
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    throw ConfigError(key_of(name), unknown_name_message(name, known, what, key_));
  }
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  for (const auto& [name, value] : object().items()) out.push_back(name);
  return out;
}

bool ConfigNode::has(std::string_view name) const { return find(name).has_value(); }

std::optional<ConfigNode> ConfigNode::find(std::string_view name) const {
  if (!value_->is_object()) {
    throw ConfigError(key_of(name),
                      fmt::format("{} must be an object holding this key, got {}", key_, describe()));
  }
  const auto it = value_->find(name);
  if (it == value_->end()) return std::nullopt;
  return ConfigNode(*it, key_of(name), scalars_);
}

ConfigNode ConfigNode::at(std::string_view name) const {
  auto node = find(name);
  if (!node) throw ConfigError(key_of(name), "missing required key");
  return *node;
}

std::size_t ConfigNode::size() const {
  if (!value_->is_array()) fail(fmt::format("expected an array, got {}", describe()));
  return value_->size();
}

ConfigNode ConfigNode::operator[](std::size_t index) const {
  return ConfigNode((*value_)[index], key_ + "[" + std::to_string(index) + "]", scalars_);
}

double ConfigNode::number(Range range) const {
  std::optional<double> value;
  if (value_->is_number()) {
    value = value_->get<double>();
  } else if (scalars_ == Scalars::Text && value_->is_string()) {
    value = parse_number(value_->get<std::string>());
  }
  if (!value) fail(fmt::format("expected a number, got {}", describe()));
  if (!std::isfinite(*value)) fail("value is not finite");
  if (*value < range.min || *value > range.max) {
    fail(fmt::format("must be {}, got {}", range_text(range.min, range.max, false), *value));
  }
  return *value;
}

std::int64_t ConfigNode::integer(IntRange range) const {
  const auto out_of_range = [&](const std::string& got) {
    fail(fmt::format("must be an integer {}, got {}",
                     range_text(static_cast<double>(range.min), static_cast<double>(range.max), true), got));
  };
  std::int64_t value = 0;
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(range.max)) out_of_range(describe());
    value = static_cast<std::int64_t>(u);
  } else if (value_->is_number_integer()) {
    value = value_->get<std::int64_t>();
  } else if (scalars_ == Scalars::Text && value_->is_string()) {
    const std::string& text = value_->get_ref<const std::string&>();
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec == std::errc::result_out_of_range) out_of_range(describe());
    if (ec != std::errc() || ptr != text.data() + text.size())
      fail(fmt::format("expected an integer, got {}", describe()));
  } else {
    const double d = number();  // names a wrong type or a non-finite value
    if (d != std::floor(d)) fail(fmt::format("expected an integer, got {}", describe()));
    if (d < static_cast<double>(range.min) || d > static_cast<double>(range.max))
      out_of_range(fmt::format("{}", d));
    value = static_cast<std::int64_t>(d);
  }
  if (value < range.min || value > range.max) out_of_range(std::to_string(value));
  return value;
}

bool ConfigNode::boolean() const {
  if (value_->is_boolean()) return value_->get<bool>();
  if (scalars_ == Scalars::Text && value_->is_string()) {
    const std::string& t = value_->get_ref<const std::string&>();
    if (t == "1" || t == "true" || t == "on" || t == "yes") return true;
    if (t == "0" || t == "false" || t == "off" || t == "no") return false;
  }
  fail(fmt::format("expected true or false, got {}", describe()));
}

std::string ConfigNode::string() const {
  if (!value_->is_string()) fail(fmt::format("expected a string, got {}", describe()));
  return value_->get<std::string>();
}

std::string ConfigNode::choice(const std::vector<std::string_view>& names) const {
  std::string value = string();
  if (std::find(names.begin(), names.end(), value) == names.end()) {
    const auto near = nearest_name(value, names);
    fail(fmt::format("'{}' is not one of {}{}", value, join(names),
                     near ? "; did you mean '" + *near + "'?" : ""));
  }
  return value;
}

std::string ConfigNode::text() const {
  if (value_->is_string()) return value_->get<std::string>();
  if (value_->is_boolean()) return value_->get<bool>() ? "true" : "false";
  if (value_->is_number_integer()) return std::to_string(value_->get<std::int64_t>());
  if (value_->is_number()) return value_->dump();
  fail(fmt::format("must be a string, number or boolean, not {}", describe()));
}

std::vector<double> ConfigNode::numbers(std::size_t min_size) const {
  if (!value_->is_array() || value_->size() < min_size) {
    fail(fmt::format("expected an array of at least {} number{}", min_size, min_size == 1 ? "" : "s"));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < value_->size(); ++i) out.push_back((*this)[i].number());
  return out;
}

std::vector<double> ConfigNode::numbers_exactly(std::size_t n) const {
  if (!value_->is_array() || value_->size() != n) fail(fmt::format("expected an array of {} numbers", n));
  return numbers(n);
}

void ConfigNode::read(std::string_view name, double& out, Range range) const {
  if (const auto node = find(name)) out = node->number(range);
}

void ConfigNode::read(std::string_view name, int& out, IntRange range) const {
  if (const auto node = find(name)) out = static_cast<int>(node->integer(range));
}

void ConfigNode::read(std::string_view name, std::uint64_t& out) const {
  if (const auto node = find(name)) {
    out = static_cast<std::uint64_t>(node->integer({0, std::numeric_limits<std::int64_t>::max()}));
  }
}

void ConfigNode::read(std::string_view name, bool& out) const {
  if (const auto node = find(name)) out = node->boolean();
}

void ConfigNode::read(std::string_view name, std::string& out) const {
  if (const auto node = find(name)) out = node->string();
}

void ConfigNode::read(std::string_view name, std::vector<double>& out) const {
  if (const auto node = find(name)) out = node->numbers();
}

void rethrow_with_source(const ConfigError& error, const std::string& source) {
  std::string message = error.what();
  const std::string prefix = error.key() + ": ";
  if (!error.key().empty() && message.rfind(prefix, 0) == 0) message.erase(0, prefix.size());
  throw ConfigError(error.key(), source + ": " + message);
}

}  // namespace omniprof
