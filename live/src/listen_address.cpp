// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/live/listen_address.hpp"

#include <boost/asio/ip/address.hpp>
#include <charconv>

#include "omniprof/core/errors.hpp"

namespace omniprof {

ListenAddress parse_listen_address(const std::string& text, const std::string& key) {
  ListenAddress out;
  std::string port = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    std::string addr = text.substr(0, colon);
    if (addr.size() >= 2 && addr.front() == '[' && addr.back() == ']') addr = addr.substr(1, addr.size() - 2);
    boost::system::error_code ec;
    boost::asio::ip::make_address(addr, ec);
    if (ec) throw ConfigError(key, "'" + addr + "' is not a numeric IP address (for example 0.0.0.0 or ::1)");
    out.address = addr;
    port = text.substr(colon + 1);
  }
  unsigned value = 0;
  const auto [end, err] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || err != std::errc() || end != port.data() + port.size() || value > 65535) {
    throw ConfigError(key, "'" + port + "' is not a port number (0-65535)");
  }
  out.port = static_cast<std::uint16_t>(value);
  return out;
}

}  // namespace omniprof
