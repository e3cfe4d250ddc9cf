// SPDX-License-Identifier: BSD-3-Clause
#include "known_names.hpp"

#include <algorithm>

namespace omniprof {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> nearest_name(std::string_view name, const std::vector<std::string_view>& known,
                                        std::size_t max_distance) {
  std::optional<std::string> best;
  std::size_t best_distance = max_distance + 1;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(name, k);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(k);
    }
  }
  return best;
}

std::optional<std::string> suggestion(std::string_view name, const std::vector<std::string_view>& known) {
  if (auto near = nearest_name(name, known)) return near;
  for (const auto& k : known) {
    if (name.size() >= 3 && k.substr(0, name.size()) == name) return std::string(k);
  }
  return std::nullopt;
}

std::string unknown_name_message(std::string_view name, const std::vector<std::string_view>& known,
                                 std::string_view what, const std::string& prefix) {
  const auto full = [&](std::string_view n) {
    return prefix.empty() ? std::string(n) : prefix + "." + std::string(n);
  };
  std::string text = "unknown " + std::string(what) + "; ";
  if (const auto near = suggestion(name, known)) return text + "did you mean '" + full(*near) + "'?";
  text += "known: ";
  for (std::size_t i = 0; i < known.size(); ++i) text += (i ? ", " : "") + std::string(known[i]);
  return text;
}

}  // namespace omniprof
