// SPDX-License-Identifier: BSD-3-Clause
#include "number_text.hpp"

#include <charconv>

namespace omniprof {

std::string number_text(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return {text, end};
}

}  // namespace omniprof
