// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/uri.hpp"

#include <algorithm>

#include "known_names.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {

Uri parse_uri(const std::string& text, const std::string& key) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0) {
    throw ConfigError(key, "'" + text + "' is not a URI (scheme:target)");
  }
  Uri uri;
  uri.scheme = text.substr(0, colon);
  uri.target = text.substr(colon + 1);
  if (const auto q = uri.target.find('?'); q != std::string::npos) {
    const std::string query = uri.target.substr(q + 1);
    uri.target.resize(q);
    std::size_t start = 0;
    while (start <= query.size()) {
      const auto amp = query.find('&', start);
      const std::string pair =
          query.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
      if (!pair.empty()) {
        const auto eq = pair.find('=');
        uri.options[pair.substr(0, eq)] = eq == std::string::npos ? "" : pair.substr(eq + 1);
      }
      if (amp == std::string::npos) break;
      start = amp + 1;
    }
  }
  return uri;
}

void expect_options(const Uri& uri, const std::vector<std::string_view>& known, const std::string& key) {
  for (const auto& [name, value] : uri.options) {
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    throw ConfigError(key + "." + name, unknown_name_message(name, known, uri.scheme + ": option", key));
  }
}

}  // namespace omniprof
