// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The page's files, looked up safely under the assets folder.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace omniprof::live {

struct StaticFile {
  std::string body;
  std::string content_type;
};

/// The file an HTTP target names under `root` ("/" is index.html; a query is ignored).
/// nullopt for anything outside `root`, a hidden name, a folder or a missing file.
std::optional<StaticFile> load_static_file(const std::filesystem::path& root, std::string_view target);

}  // namespace omniprof::live
