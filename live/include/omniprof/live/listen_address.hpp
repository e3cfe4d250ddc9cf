// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Where the live server listens: "[ADDR:]PORT" from the command line.
#include <cstdint>
#include <string>

namespace omniprof {

struct ListenAddress {
  std::string address = "127.0.0.1";  ///< loopback unless another address is given explicitly
  std::uint16_t port = 8765;          ///< Foxglove's default
};

/// Parses "PORT", "ADDR:PORT" or "[IPv6]:PORT" (PORT 0: any free port). Throws ConfigError
/// naming `key` for a bad port or an address that is not a numeric IPv4/IPv6 address.
ListenAddress parse_listen_address(const std::string& text, const std::string& key = "--listen");

}  // namespace omniprof
