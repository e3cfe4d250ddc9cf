// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// CRC-32 (IEEE 802.3, reflected, as zlib's crc32()): the checksum of the binary pose
// packets and of MCAP's records.
#include <cstdint>
#include <span>

namespace omniprof {

/// Continues `crc` (0 to start) over `data`: crc32(crc32(0, a), b) == crc32(0, a + b).
std::uint32_t crc32(std::uint32_t crc, std::span<const std::uint8_t> data);

/// The checksum of `data` alone.
inline std::uint32_t crc32(std::span<const std::uint8_t> data) { return crc32(0, data); }

}  // namespace omniprof
