// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/live/live_assets.hpp"

#include "omniprof/core/errors.hpp"

namespace omniprof {

std::filesystem::path default_live_assets() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "omniprof" / "live";
    if (std::filesystem::is_regular_file(installed / "index.html", ec)) return installed;
  }
  const std::filesystem::path source = OMNIPROF_LIVE_SOURCE_ASSETS;
  if (std::filesystem::is_regular_file(source / "index.html", ec)) return source;
  throw IoError("the live page's files are missing (looked in " + exe.parent_path().parent_path().string() +
                "/share/omniprof/live and " + source.string() + ")");
}

}  // namespace omniprof
