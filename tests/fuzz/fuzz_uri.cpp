// SPDX-License-Identifier: BSD-3-Clause
// Source URIs: scheme, target and ?key=value options.
#include <cstddef>
#include <cstdint>
#include <string>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/uri.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)omniprof::parse_uri(std::string(reinterpret_cast<const char*>(data), size), "source");
  } catch (const omniprof::Error&) {
  }
  return 0;
}
