// SPDX-License-Identifier: BSD-3-Clause
#include "mcap_writer.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/crc32.hpp"

namespace omniprof {
namespace {

constexpr std::uint8_t kMagic[] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian record fields, appended to a byte buffer.
struct Out {
  std::vector<std::uint8_t>& b;
  template <typename T>
  Out& num(T v) {
    const auto at = b.size();
    b.resize(at + sizeof v);
    std::memcpy(b.data() + at, &v, sizeof v);
    return *this;
  }
  Out& raw(std::span<const std::uint8_t> bytes) {
    b.insert(b.end(), bytes.begin(), bytes.end());
    return *this;
  }
  Out& str(std::string_view s) {
    num(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
    return *this;
  }
  // Starts a record; returns where its length goes, filled in by end().
  std::size_t begin(Op op) {
    num(static_cast<std::uint8_t>(op));
    num(std::uint64_t{0});
    return b.size();
  }
  void end(std::size_t content) {
    const std::uint64_t length = b.size() - content;
    std::memcpy(b.data() + content - 8, &length, 8);
  }
  // A uint32 byte-length-prefixed map or array: returns where the prefix goes.
  std::size_t begin_block() {
    num(std::uint32_t{0});
    return b.size();
  }
  void end_block(std::size_t at) {
    const auto length = static_cast<std::uint32_t>(b.size() - at);
    std::memcpy(b.data() + at - 4, &length, 4);
  }
};

std::span<const std::uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, Options options)
    : file_(path), options_(std::move(options)), data_crc_(0) {
  std::vector<std::uint8_t> head(std::begin(kMagic), std::end(kMagic));
  Out o{head};
  const auto at = o.begin(kHeader);
  o.str(options_.profile).str(options_.library);
  o.end(at);
  write_out(head);
}

void McapWriter::write_out(std::span<const std::uint8_t> bytes) {
  file_.write(bytes.data(), bytes.size());
  data_crc_ = crc32(data_crc_, bytes);
  position_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  auto& rec = schemas_.emplace_back();
  Out o{rec};
  const auto at = o.begin(kSchema);
  o.num(id).str(name).str(encoding).num(static_cast<std::uint32_t>(data.size())).raw(as_bytes(data));
  o.end(at);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding, const Metadata& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  auto& rec = channels_.emplace_back();
  Out o{rec};
  const auto at = o.begin(kChannel);
  o.num(id).num(schema_id).str(topic).str(message_encoding);
  const auto map = o.begin_block();
  for (const auto& [k, v] : metadata) o.str(k).str(v);
  o.end_block(map);
  o.end(at);
  chunk_.insert(chunk_.end(), rec.begin(), rec.end());
  channel_counts_[id] = 0;
  sequence_.push_back(0);
  return id;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                               std::span<const std::uint8_t> data) {
  if (channel_id >= channels_.size()) throw Error("MCAP: message on an unknown channel");
  if (chunk_index_.empty()) chunk_start_ = chunk_end_ = log_time;  // the chunk's first message
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  Out o{chunk_};
  const auto at = o.begin(kMessage);
  o.num(channel_id).num(sequence_[channel_id]++).num(log_time).num(publish_time).raw(data);
  o.end(at);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  start_time_ = message_count_ == 0 ? log_time : std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{chunk_start_, chunk_end_, position_, 0, 0, chunk_.size(), {}};
  std::vector<std::uint8_t> rec;
  Out o{rec};
  const auto at = o.begin(kChunk);
  o.num(chunk_start_).num(chunk_end_).num(std::uint64_t{chunk_.size()});
  o.num(crc32(chunk_));
  o.str("").num(std::uint64_t{chunk_.size()}).raw(chunk_);
  o.end(at);
  index.length = rec.size();
  const std::uint64_t index_start = position_ + rec.size();
  for (const auto& [channel, entries] : chunk_index_) {
    index.index_offsets[channel] = position_ + rec.size();
    const auto mi = o.begin(kMessageIndex);
    o.num(channel);
    const auto arr = o.begin_block();
    for (const auto& [time, offset] : entries) o.num(time).num(offset);
    o.end_block(arr);
    o.end(mi);
  }
  index.index_length = position_ + rec.size() - index_start;
  write_out(rec);
  chunks_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
  chunk_start_ = chunk_end_ = 0;
}

std::vector<std::uint8_t> McapWriter::summary(std::uint64_t summary_start) const {
  std::vector<std::uint8_t> s;
  Out o{s};
  struct Group {
    Op op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](Op op, auto&& write) {
    const std::size_t begin = s.size();
    write();
    if (s.size() > begin) groups.push_back({op, summary_start + begin, s.size() - begin});
  };
  group(kSchema, [&] {
    for (const auto& r : schemas_) o.raw(r);
  });
  group(kChannel, [&] {
    for (const auto& r : channels_) o.raw(r);
  });
  group(kStatistics, [&] {
    const auto at = o.begin(kStatistics);
    o.num(message_count_).num(static_cast<std::uint16_t>(schemas_.size()));
    o.num(static_cast<std::uint32_t>(channels_.size())).num(std::uint32_t{0}).num(std::uint32_t{0});
    o.num(static_cast<std::uint32_t>(chunks_.size())).num(start_time_).num(end_time_);
    const auto map = o.begin_block();
    for (const auto& [channel, count] : channel_counts_) o.num(channel).num(count);
    o.end_block(map);
    o.end(at);
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& c : chunks_) {
      const auto at = o.begin(kChunkIndex);
      o.num(c.start_time).num(c.end_time).num(c.offset).num(c.length);
      const auto map = o.begin_block();
      for (const auto& [channel, offset] : c.index_offsets) o.num(channel).num(offset);
      o.end_block(map);
      o.num(c.index_length).str("").num(c.records_size).num(c.records_size);
      o.end(at);
    }
  });
  const std::uint64_t offsets_start = summary_start + s.size();
  for (const Group& g : groups) {
    const auto at = o.begin(kSummaryOffset);
    o.num(static_cast<std::uint8_t>(g.op)).num(g.start).num(g.length);
    o.end(at);
  }
  // Footer: summary start, summary offset start, and the CRC of everything from the
  // summary start up to that CRC.
  o.num(static_cast<std::uint8_t>(kFooter)).num(std::uint64_t{20}).num(summary_start).num(offsets_start);
  o.num(crc32(s));
  o.raw(kMagic);
  return s;
}

void McapWriter::commit() {
  flush_chunk();
  std::vector<std::uint8_t> end;
  Out o{end};
  const auto at = o.begin(kDataEnd);
  o.num(data_crc_);
  o.end(at);
  write_out(end);
  const std::vector<std::uint8_t> tail = summary(position_);
  file_.write(tail.data(), tail.size());
  file_.commit();
}

}  // namespace omniprof
