// SPDX-License-Identifier: BSD-3-Clause
// Numbers in laser controller replies.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "reply_number.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)omniprof::detail::number_with_unit(text);
  (void)omniprof::detail::hex_word(text);
  (void)omniprof::detail::trim(text);
  return 0;
}
