// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// CLI11 checks of numeric options, so that a value that is not a number, not finite or
// outside what the option allows is a usage error (exit 2) naming the option and the
// allowed values in words ("at least 1", "from 0 to 65535"), never a 309-digit bound.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace omniprof::cli {

/// The values a numeric option allows: [min, max], or (min, max] when `min_open`.
template <class T>
struct NumberBounds {
  T min = std::numeric_limits<T>::lowest();
  T max = std::numeric_limits<T>::max();
  bool min_open = false;

  std::string text() const {
    const bool low = min != std::numeric_limits<T>::lowest();
    const bool high = max != std::numeric_limits<T>::max();
    const std::string from = fmt::format("{} {}", min_open ? "above" : "at least", min);
    if (low && high)
      return min_open ? fmt::format("{} and at most {}", from, max) : fmt::format("from {} to {}", min, max);
    if (low) return from;
    if (high) return fmt::format("at most {}", max);
    return std::is_integral_v<T> ? fmt::format("an integer from {} to {}", min, max) : "a finite number";
  }
  bool contains(T value) const { return (min_open ? value > min : value >= min) && value <= max; }
};

namespace detail {

/// A whole decimal integer; `fits` is false for one the type cannot hold ("-3" for an
/// unsigned option, more digits than it has).
template <class T>
std::optional<T> parse_integer(std::string_view text, bool& fits) {
  if (text.size() > 1 && text[0] == '+') text.remove_prefix(1);
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  fits = true;
  if (ec == std::errc() && end == text.data() + text.size()) return value;
  const std::size_t sign = text[0] == '-' ? 1 : 0;
  fits = !(text.size() > sign && text.find_first_not_of("0123456789", sign) == std::string_view::npos);
  return std::nullopt;
}

}  // namespace detail

/// The check of an option holding a T: syntax, finiteness and `bounds`. Named "number", so
/// number_syntax_checks() leaves the option alone.
template <class T>
CLI::Validator number_check(NumberBounds<T> bounds) {
  auto check = [bounds](std::string& text) -> std::string {
    if (text.empty()) return "an empty value is not a number";
    if constexpr (std::is_integral_v<T>) {
      bool fits = true;
      const std::optional<T> value = detail::parse_integer<T>(text, fits);
      if (!fits) return fmt::format("{} is out of range: allowed {}", text, bounds.text());
      if (!value) return fmt::format("'{}' is not an integer", text);
      if (!bounds.contains(*value)) return fmt::format("{} is out of range: allowed {}", text, bounds.text());
    } else {
      char* end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (end != text.c_str() + text.size() || std::isspace(static_cast<unsigned char>(text[0])))
        return fmt::format("'{}' is not a number", text);
      if (!std::isfinite(value))
        return fmt::format("{} is not a finite number: allowed {}", text, bounds.text());
      if (!bounds.contains(static_cast<T>(value)))
        return fmt::format("{} is out of range: allowed {}", text, bounds.text());
    }
    return {};
  };
  return CLI::Validator(check, bounds.text(), "number");
}

/// [min, max].
template <class T>
CLI::Validator number_in(T min, T max) {
  return number_check<T>({min, max, false});
}
/// [min, the type's largest].
template <class T>
CLI::Validator at_least(T min) {
  return number_check<T>({min, std::numeric_limits<T>::max(), false});
}
/// (min, max]: a length, a rate, a tolerance.
template <class T>
CLI::Validator above(T min, T max = std::numeric_limits<T>::max()) {
  return number_check<T>({min, max, true});
}
/// Any finite value / any value of the type.
template <class T>
CLI::Validator any_number() {
  return number_check<T>({});
}

/// Gives every numeric option of `app` and its subcommands without a number_check() the
/// syntax check of its kind (INT, UINT, FLOAT), so none is left to CLI11's "Could not
/// convert" or accepts NaN.
inline void number_syntax_checks(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    try {
      opt->get_validator("number");
      continue;
    } catch (const CLI::OptionNotFound&) {
    }
    const std::string type = opt->get_type_name();
    if (type.rfind("UINT", 0) == 0) {
      opt->check(any_number<std::uint64_t>());
    } else if (type.rfind("INT", 0) == 0) {
      opt->check(any_number<std::int64_t>());
    } else if (type.rfind("FLOAT", 0) == 0) {
      opt->check(any_number<double>());
    }
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) number_syntax_checks(*sub);
}

}  // namespace omniprof::cli
