// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `scheme:target[?key=value&...]`, the one URI form of sources, lasers and
// odometry links.
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace omniprof {

struct Uri {
  std::string scheme;                          ///< before the first ':'
  std::string target;                          ///< between ':' and '?'
  std::map<std::string, std::string> options;  ///< the query's key=value pairs ("" for a bare key)
};

/// Splits `text`; throws ConfigError naming `key` (the option that held the URI)
/// when there is no scheme.
Uri parse_uri(const std::string& text, const std::string& key);

/// Refuses every option of `uri` not in `known`: a ConfigError naming `key.option` and
/// the nearest known option, so `laser:...?baud_rate=9600` does not open with a default.
void expect_options(const Uri& uri, const std::vector<std::string_view>& known, const std::string& key);

}  // namespace omniprof
