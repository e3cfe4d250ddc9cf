// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Near-miss suggestions for unknown keys, shared by the URI options check here and the
// config reader of io, so every "unknown key" message reads the same.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace omniprof {

/// Levenshtein distance, for "did you mean ...?".
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The entry of `known` nearest to `name` if within `max_distance` edits.
std::optional<std::string> nearest_name(std::string_view name, const std::vector<std::string_view>& known,
                                        std::size_t max_distance = 2);

/// A near miss, or a known name that `name` begins (a unit suffix left out: exposure_us).
std::optional<std::string> suggestion(std::string_view name, const std::vector<std::string_view>& known);

/// "unknown WHAT; did you mean 'KEY'?" or "unknown WHAT; known: a, b"; `key_of` turns a
/// member name into its full key.
std::string unknown_name_message(std::string_view name, const std::vector<std::string_view>& known,
                                 std::string_view what, const std::string& prefix);

}  // namespace omniprof
