// SPDX-License-Identifier: BSD-3-Clause
// Frame ids to frame indices: wrap-around, losses, late frames, unknown ids, restarts.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "frame_indexer.hpp"

namespace omniprof {
namespace {

struct Fed {
  std::vector<std::uint64_t> indices;
  std::int64_t dropped = 0;
};

Fed feed(FrameIndexer& indexer, const std::vector<std::uint64_t>& ids) {
  Fed r;
  for (const std::uint64_t id : ids) {
    const FrameIndexer::Step s = indexer.next(id);
    r.indices.push_back(s.index);
    r.dropped += s.dropped;
  }
  return r;
}

using Indices = std::vector<std::uint64_t>;

TEST(FrameIndexer, StartsAtTheFirstIdAndUnwrapsSixteenBitIds) {
  FrameIndexer x(16);
  const Fed r = feed(x, {65533, 65534, 65535, 1, 2});
  EXPECT_EQ(r.indices, (Indices{65533, 65534, 65535, 65536, 65537}));
  EXPECT_EQ(r.dropped, 0);
}

TEST(FrameIndexer, SkippedIdsAreDroppedFramesAndALateOneTakesItsOwnPlaceBack) {
  FrameIndexer x(16);
  const Fed r = feed(x, {10, 11, 14, 12, 15});
  EXPECT_EQ(r.indices, (Indices{10, 11, 14, 12, 15}));
  EXPECT_EQ(r.dropped, 1);  // 12 and 13 were skipped, 12 came late
}

TEST(FrameIndexer, AnUnknownIdTakesTheNextPlaceAndCountsNothing) {
  // Aravis reports id 0 for some frames under packet loss: that must neither reset the
  // reference (the next real id would look thousands of frames ahead) nor count drops.
  FrameIndexer x(16);
  const Fed r = feed(x, {6650, 6651, 0, 6653, 0, 0, 6656});
  EXPECT_EQ(r.indices, (Indices{6650, 6651, 6652, 6653, 6654, 6655, 6656}));
  EXPECT_EQ(r.dropped, 0);
}

TEST(FrameIndexer, UnknownIdsFirstStillStartACount) {
  FrameIndexer x(16);
  const Fed r = feed(x, {0, 0, 7, 8});
  EXPECT_EQ(r.indices, (Indices{0, 1, 2, 3}));
  EXPECT_EQ(r.dropped, 0);
}

TEST(FrameIndexer, ACounterThatRestartsOrStandsStillCountsOn) {
  FrameIndexer x(4);
  const Fed r = feed(x, {100, 101, 1, 2, 2, 3});
  EXPECT_EQ(r.indices, (Indices{100, 101, 102, 103, 104, 105}));
  EXPECT_EQ(r.dropped, 0);
}

TEST(FrameIndexer, ANewConnectionContinuesTheNumbering) {
  FrameIndexer x(16);
  feed(x, {5, 6});
  x.reconnect();
  const Fed r = feed(x, {1, 2, 4});
  EXPECT_EQ(r.indices, (Indices{7, 8, 10}));
  EXPECT_EQ(r.dropped, 1);
  EXPECT_EQ(x.last_index(), 10U);
}

TEST(FrameIndexer, WideIdsAreNotWrapped) {
  FrameIndexer x(16);
  const Fed r = feed(x, {70000, 70001, 70003});
  EXPECT_EQ(r.indices, (Indices{70000, 70001, 70003}));
  EXPECT_EQ(r.dropped, 1);
}

}  // namespace
}  // namespace omniprof
