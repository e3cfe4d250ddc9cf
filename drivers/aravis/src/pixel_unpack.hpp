// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Packed GenICam grey formats to 16-bit pixels.
#include <cstddef>
#include <cstdint>

namespace omniprof {

enum class PackedLayout : std::uint8_t {
  Mono10Packed,  ///< GigE Vision: 2 pixels in 3 bytes, high bits in bytes 0 and 2, low bits in byte 1
  Mono12Packed,  ///< GigE Vision: 2 pixels in 3 bytes, same arrangement with 4 low bits
  Mono10p,       ///< PFNC: little-endian bit stream, 4 pixels in 5 bytes
  Mono12p,       ///< PFNC: little-endian bit stream, 2 pixels in 3 bytes
};

/// Bytes `pixels` pixels occupy in `layout` (rounded up to whole bytes).
std::size_t packed_size(PackedLayout layout, std::size_t pixels);
/// Bits of each pixel (10 or 12).
int packed_bit_depth(PackedLayout layout);
/// Unpacks `pixels` values from `in` (at least packed_size bytes) into `out`.
void unpack_mono(PackedLayout layout, const std::uint8_t* in, std::size_t pixels, std::uint16_t* out);

}  // namespace omniprof
