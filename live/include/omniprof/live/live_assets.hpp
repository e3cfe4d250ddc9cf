// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Where the live page's files are: installed beside the program, or in the source tree.
#include <filesystem>

namespace omniprof {

/// PREFIX/share/omniprof/live when the running program is installed as PREFIX/bin/omniprof,
/// else the source tree's live/web (a build tree). Throws IoError when neither exists.
std::filesystem::path default_live_assets();

}  // namespace omniprof
