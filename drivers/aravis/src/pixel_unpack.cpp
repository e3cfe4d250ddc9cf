// SPDX-License-Identifier: BSD-3-Clause
#include "pixel_unpack.hpp"

namespace omniprof {

std::size_t packed_size(PackedLayout layout, std::size_t pixels) {
  const std::size_t bits = pixels * static_cast<std::size_t>(packed_bit_depth(layout));
  const bool pairs = layout == PackedLayout::Mono10Packed || layout == PackedLayout::Mono12Packed;
  // The GigE Vision layouts always fill whole 3-byte groups of two pixels.
  return pairs ? (pixels + 1) / 2 * 3 : (bits + 7) / 8;
}

int packed_bit_depth(PackedLayout layout) {
  return layout == PackedLayout::Mono10Packed || layout == PackedLayout::Mono10p ? 10 : 12;
}

void unpack_mono(PackedLayout layout, const std::uint8_t* in, std::size_t pixels, std::uint16_t* out) {
  switch (layout) {
    case PackedLayout::Mono12Packed:
    case PackedLayout::Mono10Packed: {
      const int low = layout == PackedLayout::Mono12Packed ? 4 : 2;
      const unsigned mask = (1u << low) - 1u;
      std::size_t i = 0;
      for (; i + 1 < pixels; i += 2, in += 3) {
        out[i] = static_cast<std::uint16_t>((in[0] << low) | (in[1] & mask));
        out[i + 1] = static_cast<std::uint16_t>((in[2] << low) | ((in[1] >> 4) & mask));
      }
      if (i < pixels) out[i] = static_cast<std::uint16_t>((in[0] << low) | (in[1] & mask));
      return;
    }
    case PackedLayout::Mono12p: {
      std::size_t i = 0;
      for (; i + 1 < pixels; i += 2, in += 3) {
        out[i] = static_cast<std::uint16_t>(in[0] | ((in[1] & 0x0F) << 8));
        out[i + 1] = static_cast<std::uint16_t>((in[1] >> 4) | (in[2] << 4));
      }
      if (i < pixels) out[i] = static_cast<std::uint16_t>(in[0] | ((in[1] & 0x0F) << 8));
      return;
    }
    case PackedLayout::Mono10p: {
      std::size_t i = 0;
      for (; i + 3 < pixels; i += 4, in += 5) {
        const std::uint64_t w = static_cast<std::uint64_t>(in[0]) | static_cast<std::uint64_t>(in[1]) << 8 |
                                static_cast<std::uint64_t>(in[2]) << 16 |
                                static_cast<std::uint64_t>(in[3]) << 24 |
                                static_cast<std::uint64_t>(in[4]) << 32;
        for (int k = 0; k < 4; ++k) out[i + k] = static_cast<std::uint16_t>((w >> (10 * k)) & 0x3FF);
      }
      // Tail: read the remaining bits one pixel at a time from the bit stream.
      for (std::size_t bit = 0; i < pixels; ++i, bit += 10) {
        std::uint32_t v = 0;
        for (int b = 0; b < 10; ++b) {
          const std::size_t pos = bit + static_cast<std::size_t>(b);
          v |= static_cast<std::uint32_t>((in[pos / 8] >> (pos % 8)) & 1u) << b;
        }
        out[i] = static_cast<std::uint16_t>(v);
      }
      return;
    }
  }
}

}  // namespace omniprof
