// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Numbers in the ASCII replies of laser controllers.
#include <cstdint>
#include <optional>
#include <string_view>

namespace omniprof::detail {

/// A finite decimal number, optionally followed by a unit made of letters
/// ("24.5C", "0.0100W"); nullopt for anything else.
std::optional<double> number_with_unit(std::string_view text);
/// A 32-bit word in hexadecimal ("C8001002", "0x04000000"); nullopt otherwise.
std::optional<std::uint32_t> hex_word(std::string_view text);
/// `text` without surrounding blanks.
std::string_view trim(std::string_view text);

}  // namespace omniprof::detail
