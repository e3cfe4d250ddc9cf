// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A small streaming MCAP writer (mcap.dev/spec): uncompressed chunks, each followed by
// its message indexes, and a summary section (schemas, channels, statistics, chunk
// indexes, summary offsets) so indexed readers can seek. Written atomically.
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "omniprof/io/atomic_file.hpp"

namespace omniprof {

class McapWriter {
 public:
  struct Options {
    std::string profile = "ros2";
    std::string library = "omniprof";
    std::size_t chunk_size = 4u << 20;  ///< a chunk is closed once its records reach this many bytes
  };
  using Metadata = std::vector<std::pair<std::string, std::string>>;

  /// Writes magic and header to a temporary file; throws IoError.
  McapWriter(const std::filesystem::path& path, Options options);
  /// Returns the schema id (1, 2, ...).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// Returns the channel id (0, 1, ...).
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding, const Metadata& metadata);
  /// Times in nanoseconds; throws IoError.
  void write_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                     std::span<const std::uint8_t> data);
  /// Closes the last chunk, writes the summary and footer, renames into place.
  void commit();
  std::uint64_t messages() const { return message_count_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, records_size;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void write_out(std::span<const std::uint8_t> bytes);  // to the file, through the data-section CRC
  void flush_chunk();
  std::vector<std::uint8_t> summary(std::uint64_t summary_start) const;

  AtomicFile file_;
  Options options_;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_;                                     // of the data section so far
  std::vector<std::vector<std::uint8_t>> schemas_, channels_;  // their records, repeated in the summary
  std::vector<std::uint8_t> chunk_;                            // records of the open chunk
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndex> chunks_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  std::vector<std::uint32_t> sequence_;
};

}  // namespace omniprof
