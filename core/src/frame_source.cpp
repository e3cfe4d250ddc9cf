// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/frame_source.hpp"

#include <mutex>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/uri.hpp"

namespace omniprof {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, SourceFactory> factories;
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void FrameSource::Iterator::advance() {
  while (source_ != nullptr) {
    FetchResult result = source_->next(std::chrono::milliseconds(1000));
    if (result.status == FetchStatus::Frame) {
      current_ = std::move(result.frame);
      return;
    }
    if (result.status == FetchStatus::EndOfStream) {
      current_.reset();
      source_ = nullptr;
    }
  }
}

bool register_source_scheme(const std::string& scheme, SourceFactory factory) {
  auto& r = registry();
  const std::lock_guard lock(r.mutex);
  r.factories[scheme] = std::move(factory);
  return true;
}

std::unique_ptr<FrameSource> open_source(const std::string& uri, const SourceOptions& options) {
  const Uri parsed = parse_uri(uri, "source");
  const std::string& scheme = parsed.scheme;
  const std::string& rest = parsed.target;
  SourceOptions merged = options;
  for (const auto& [k, v] : parsed.options) merged[k] = v;
  SourceFactory factory;
  {
    auto& r = registry();
    const std::lock_guard lock(r.mutex);
    const auto it = r.factories.find(scheme);
    if (it == r.factories.end()) {
      std::string known;
      for (const auto& [name, f] : r.factories) known += (known.empty() ? "" : ", ") + name + ":";
      throw ConfigError("source", "unknown source scheme '" + scheme + ":' (registered: " + known +
                                      "; a program registers the schemes of the components it links)");
    }
    factory = it->second;
  }
  return factory(rest, merged);
}

}  // namespace omniprof
