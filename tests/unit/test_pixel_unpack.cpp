// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "pixel_unpack.hpp"

using namespace omniprof;

namespace {

// Independent packers written from the format definitions, bit by bit.
std::vector<std::uint8_t> pack_bitstream(const std::vector<std::uint16_t>& v, int bits) {
  std::vector<std::uint8_t> out((v.size() * static_cast<std::size_t>(bits) + 7) / 8, 0);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int b = 0; b < bits; ++b) {
      const std::size_t pos = i * static_cast<std::size_t>(bits) + static_cast<std::size_t>(b);
      if ((v[i] >> b) & 1u) out[pos / 8] = static_cast<std::uint8_t>(out[pos / 8] | (1u << (pos % 8)));
    }
  return out;
}

std::vector<std::uint8_t> pack_gige(const std::vector<std::uint16_t>& v, int bits) {
  const int low = bits - 8;
  std::vector<std::uint8_t> out((v.size() + 1) / 2 * 3, 0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::uint8_t* g = &out[i / 2 * 3];
    const bool second = i % 2 == 1;
    g[second ? 2 : 0] = static_cast<std::uint8_t>(v[i] >> low);
    g[1] = static_cast<std::uint8_t>(g[1] | ((v[i] & ((1u << low) - 1)) << (second ? 4 : 0)));
  }
  return out;
}

std::vector<std::uint16_t> random_pixels(std::size_t n, int bits, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint16_t> v(n);
  for (auto& x : v) x = static_cast<std::uint16_t>(rng() & ((1u << bits) - 1));
  return v;
}

}  // namespace

TEST(PixelUnpack, EveryLayoutRoundTripsIncludingOddTails) {
  struct Case {
    PackedLayout layout;
    int bits;
    bool gige;
  };
  for (const Case c : {Case{PackedLayout::Mono10Packed, 10, true}, Case{PackedLayout::Mono12Packed, 12, true},
                       Case{PackedLayout::Mono10p, 10, false}, Case{PackedLayout::Mono12p, 12, false}}) {
    for (const std::size_t n :
         {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7}, std::size_t{1000}}) {
      const auto pixels =
          random_pixels(n, c.bits, static_cast<unsigned>(n) * 31u + static_cast<unsigned>(c.bits));
      const auto packed = c.gige ? pack_gige(pixels, c.bits) : pack_bitstream(pixels, c.bits);
      EXPECT_EQ(packed_size(c.layout, n), packed.size());
      std::vector<std::uint16_t> out(n, 0xFFFF);
      unpack_mono(c.layout, packed.data(), n, out.data());
      EXPECT_EQ(out, pixels) << "layout " << static_cast<int>(c.layout) << " n " << n;
      EXPECT_EQ(packed_bit_depth(c.layout), c.bits);
    }
  }
}

TEST(PixelUnpack, GigeMono12PackedByteLayout) {
  // Pixels 0xABC and 0x123: byte0 = AB, byte1 = low nibbles (3 << 4 | C), byte2 = 12.
  const std::uint8_t in[3] = {0xAB, 0x3C, 0x12};
  std::uint16_t out[2] = {};
  unpack_mono(PackedLayout::Mono12Packed, in, 2, out);
  EXPECT_EQ(out[0], 0xABC);
  EXPECT_EQ(out[1], 0x123);
  // PFNC Mono12p of the same pixels: 0xBC, 0x3A, 0x12.
  const std::uint8_t p[3] = {0xBC, 0x3A, 0x12};
  unpack_mono(PackedLayout::Mono12p, p, 2, out);
  EXPECT_EQ(out[0], 0xABC);
  EXPECT_EQ(out[1], 0x123);
}
