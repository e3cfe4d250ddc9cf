// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/core/extract_batch.hpp"

#include "omniprof/core/errors.hpp"

namespace omniprof {

void extract_batch(const Extractor& extractor, std::span<const FrameView> frames,
                   std::span<const FrameInfo> infos, std::span<Profile> out, ThreadPool& pool) {
  if (!infos.empty() && infos.size() != frames.size()) {
    throw ConfigError("infos", "must be empty or one per frame");
  }
  if (out.size() < frames.size()) throw ConfigError("out", "needs one profile per frame");
  pool.parallel_for(frames.size(), [&](std::size_t k) {
    extractor.extract(frames[k], infos.empty() ? FrameInfo{} : infos[k], out[k]);
  });
}

}  // namespace omniprof
