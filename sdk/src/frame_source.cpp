#include "omniprof/frame_source.hpp"

#include <mutex>

#include "omniprof/errors.hpp"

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
  const auto colon = uri.find(':');
  if (colon == std::string::npos || colon == 0) {
    throw ConfigError("source", "'" + uri + "' is not a source URI (scheme:target, e.g. replay:DATASET)");
  }
  const std::string scheme = uri.substr(0, colon);
  std::string rest = uri.substr(colon + 1);
  SourceOptions merged = options;
  if (const auto q = rest.find('?'); q != std::string::npos) {
    std::string query = rest.substr(q + 1);
    rest.resize(q);
    std::size_t start = 0;
    while (start <= query.size()) {
      const auto amp = query.find('&', start);
      const std::string pair = query.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
      if (!pair.empty()) {
        const auto eq = pair.find('=');
        merged[pair.substr(0, eq)] = eq == std::string::npos ? "" : pair.substr(eq + 1);
      }
      if (amp == std::string::npos) break;
      start = amp + 1;
    }
  }
  register_builtin_sources();
  SourceFactory factory;
  {
    auto& r = registry();
    const std::lock_guard lock(r.mutex);
    const auto it = r.factories.find(scheme);
    if (it == r.factories.end()) {
      std::string known;
      for (const auto& [name, f] : r.factories) known += (known.empty() ? "" : ", ") + name + ":";
      throw ConfigError("source", "unknown source scheme '" + scheme + ":' (known: " + known + ")");
    }
    factory = it->second;
  }
  return factory(rest, merged);
}

}  // namespace omniprof
