// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A CLI11 check of an [ADDR:]PORT option, so that a bad value is a usage error.
#include <CLI/CLI.hpp>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/live/listen_address.hpp"

namespace omniprof::cli {

inline CLI::Validator listen_address_validator(std::string key) {
  return CLI::Validator(
      [key](std::string& value) {
        try {
          parse_listen_address(value, key);
          return std::string();
        } catch (const ConfigError& e) {
          return std::string(e.what());
        }
      },
      "[ADDR:]PORT");
}

}  // namespace omniprof::cli
