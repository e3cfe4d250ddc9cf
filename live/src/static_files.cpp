// SPDX-License-Identifier: BSD-3-Clause
#include "static_files.hpp"

#include <array>
#include <fstream>
#include <sstream>
#include <utility>

namespace omniprof::live {
namespace {

std::string content_type_of(const std::filesystem::path& p) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kTypes{{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".ico", "image/x-icon"},
  }};
  const std::string ext = p.extension().string();
  for (const auto& [e, type] : kTypes) {
    if (ext == e) return std::string(type);
  }
  return "application/octet-stream";
}

// Only plain names: no "..", no hidden files, no percent-encoding tricks.
bool safe_relative(std::string_view rel) {
  if (rel.find('%') != std::string_view::npos || rel.find('\\') != std::string_view::npos) return false;
  for (const auto& part : std::filesystem::path(rel)) {
    const std::string s = part.string();
    if (s.empty() || s.front() == '.') return false;
  }
  return true;
}

}  // namespace

std::optional<StaticFile> load_static_file(const std::filesystem::path& root, std::string_view target) {
  if (root.empty() || target.empty() || target.front() != '/') return std::nullopt;
  target = target.substr(0, target.find('?'));
  std::string rel(target.substr(1));
  if (rel.empty()) rel = "index.html";
  if (!safe_relative(rel)) return std::nullopt;
  const std::filesystem::path file = root / rel;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream body;
  body << in.rdbuf();
  return StaticFile{body.str(), content_type_of(file)};
}

}  // namespace omniprof::live
