// SPDX-License-Identifier: BSD-3-Clause
// Numbers in messages: a value that is far out of range must still read as a number.
#pragma once

#include <string>

namespace omniprof {

/// The shortest text that reads back as `v` ("0.25", "1e+300", "nan"): never 309 digits.
std::string number_text(double v);

}  // namespace omniprof
