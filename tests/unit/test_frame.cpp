// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/frame.hpp"
#include "omniprof/core/frame_source.hpp"

using namespace omniprof;

namespace {
struct CountingOwner : FrameBufferOwner {
  int released = 0;
  void release(void*) noexcept override { ++released; }
};
}  // namespace

TEST(Frame, PoolBufferReturnedExactlyOnce) {
  CountingOwner owner;
  std::uint8_t pixels[16] = {};
  FrameView view{pixels, 4, 4, 4, PixelFormat::Mono8, 8};
  {
    Frame a(view, {}, &owner, pixels);
    Frame b(std::move(a));
    EXPECT_TRUE(a.empty());
    Frame c;
    c = std::move(b);
    EXPECT_EQ(owner.released, 0);
    EXPECT_EQ(c.view().at(1, 1), 0);
  }
  EXPECT_EQ(owner.released, 1);
}

TEST(Frame, OwnedPixelsSurviveMoves) {
  std::vector<std::uint8_t> pixels(6 * 2, 7);
  Frame a(std::move(pixels), FrameView{nullptr, 3, 2, 6, PixelFormat::Mono16, 12}, {});
  Frame b(std::move(a));
  EXPECT_EQ(b.view().at(2, 1), 7 * 256 + 7);
  EXPECT_THROW(Frame(std::vector<std::uint8_t>(3), FrameView{nullptr, 3, 2, 6, PixelFormat::Mono16, 12}, {}),
               ConfigError);
}

TEST(Frame, ValidateView) {
  std::uint8_t pixels[16] = {};
  EXPECT_NO_THROW(validate(FrameView{pixels, 4, 4, 4, PixelFormat::Mono8, 8}));
  EXPECT_THROW(validate(FrameView{pixels, 4, 4, 3, PixelFormat::Mono8, 8}), ConfigError);
  EXPECT_THROW(validate(FrameView{nullptr, 4, 4, 4, PixelFormat::Mono8, 8}), ConfigError);
  EXPECT_THROW(validate(FrameView{pixels, 2, 2, 4, PixelFormat::Mono16, 8}), ConfigError);
}

TEST(FrameSource, UnknownSchemeNamesKnownOnes) {
  EXPECT_THROW(open_source("nonsense"), ConfigError);
  try {
    open_source("bogus:thing");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
  }
}

TEST(FrameSource, QueryOptionsReachTheFactory) {
  SourceOptions seen;
  register_source_scheme("test-scheme", [&](const std::string& rest, const SourceOptions& o) {
    seen = o;
    seen["rest"] = rest;
    return std::unique_ptr<FrameSource>();
  });
  open_source("test-scheme:target?fps=30&mode=soft", {{"extra", "1"}});
  EXPECT_EQ(seen["rest"], "target");
  EXPECT_EQ(seen["fps"], "30");
  EXPECT_EQ(seen["mode"], "soft");
  EXPECT_EQ(seen["extra"], "1");
}
