// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/raw_frames.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

static_assert(std::endian::native == std::endian::little, "the container is little endian");

constexpr std::uint64_t kAlign = kRawAlignment;
constexpr char kFileMagic[16] = "OMNIPROF-RAW/1\n";
constexpr std::uint32_t kRecordMagic = 0x5246504F;  // "OPFR"

// No camera frame is wider or taller; a record claiming more is damaged (and its size
// products cannot overflow).
constexpr std::uint32_t kMaxFrameSide = 1u << 16;

struct FileHeader {
  char magic[16];
  std::uint32_t header_size;  // offset of the first record
  std::uint32_t alignment;    // records start at multiples of this
};

struct RecordHeader {
  std::uint32_t magic;
  std::uint16_t header_size;
  std::uint8_t format;  // 0 Mono8, 1 Mono16
  std::uint8_t bit_depth;
  std::uint64_t index;
  std::int64_t device_timestamp_ns;
  std::int64_t host_timestamp_ns;
  std::uint32_t width;
  std::uint32_t height;
  std::uint64_t payload_size;
  std::uint64_t record_size;  // header + payload + padding
  std::uint8_t status;
  std::uint8_t reserved[3];
  std::uint32_t checksum;  // FNV-1a of the 60 bytes before it
};
static_assert(sizeof(RecordHeader) == 64);

// Right after the record header, in the rest of its block (zeros in files written before it
// existed, which readers take as "exposure unknown").
struct RecordExposure {
  std::uint32_t magic;
  std::uint32_t reserved;
  double exposure_us;
  double gain_db;
  std::uint32_t reserved2;
  std::uint32_t checksum;  // FNV-1a of the 28 bytes before it
};
static_assert(sizeof(RecordExposure) == 32);
constexpr std::uint32_t kExposureMagic = 0x5845504F;  // "OPEX"

std::uint32_t fnv1a(const void* data, std::size_t size) {
  std::uint32_t h = 2166136261u;
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 16777619u;
  return h;
}

std::uint64_t round_up(std::uint64_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

std::string errno_text() { return std::strerror(errno); }

// Writes every iovec, resuming after partial writes and EINTR. Direct I/O that the file
// system refuses (EINVAL: no support, or a remainder no longer aligned after a short
// write) is turned off and the write retried through the page cache.
void write_all(int fd, iovec* iov, int count, const std::filesystem::path& path, bool& direct) {
  while (count > 0) {
    const ssize_t n = ::writev(fd, iov, count);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EINVAL && direct) {
        const int flags = ::fcntl(fd, F_GETFL);
        if (flags >= 0 && ::fcntl(fd, F_SETFL, flags & ~O_DIRECT) == 0) {
          direct = false;
          continue;
        }
      }
      throw IoError("cannot write " + path.string() + ": " + errno_text());
    }
    auto left = static_cast<std::size_t>(n);
    while (count > 0 && left >= iov->iov_len) {
      left -= iov->iov_len;
      ++iov;
      --count;
    }
    if (count > 0) {
      iov->iov_base = static_cast<std::uint8_t*>(iov->iov_base) + left;
      iov->iov_len -= left;
    }
  }
}

bool aligned(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % kAlign == 0; }

// Reads exactly `size` bytes at `offset`; a short read means the file ends there. `what()`
// names the frame, formatted only for the error.
template <typename What>
void read_exact(int fd, std::uint64_t offset, std::uint64_t size, std::uint8_t* dst,
                const std::filesystem::path& path, const What& what) {
  std::uint64_t done = 0;
  while (done < size) {
    const ssize_t n = ::pread(fd, dst + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw FormatError(
          fmt::format("{}: {} is cut short ({} of {} bytes)", path.string(), what(), done, size));
    done += static_cast<std::uint64_t>(n);
  }
}

}  // namespace

void FreeAligned::operator()(std::uint8_t* p) const noexcept { std::free(p); }

AlignedBytes allocate_aligned(std::size_t bytes) {
  auto* p = static_cast<std::uint8_t*>(std::aligned_alloc(kAlign, round_up(bytes)));
  if (p == nullptr) throw std::bad_alloc();
  std::memset(p, 0, round_up(bytes));
  return AlignedBytes(p);
}

RawFrameWriter::RawFrameWriter(const std::filesystem::path& path)
    : path_(path), header_(allocate_aligned(kAlign)), tail_(allocate_aligned(kAlign)) {
  constexpr int kFlags = O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC;
  fd_ = ::open(path.c_str(), kFlags | O_DIRECT, 0644);
  direct_ = fd_ >= 0;
  if (fd_ < 0 && errno == EINVAL) fd_ = ::open(path.c_str(), kFlags, 0644);  // no direct I/O here
  if (fd_ < 0) throw IoError("cannot create " + path.string() + ": " + errno_text());
  FileHeader fh{};
  std::memcpy(fh.magic, kFileMagic, sizeof fh.magic);
  fh.header_size = kAlign;
  fh.alignment = kAlign;
  std::memcpy(header_.get(), &fh, sizeof fh);
  iovec iov{header_.get(), kAlign};
  try {
    write_all(fd_, &iov, 1, path_, direct_);
  } catch (...) {
    ::close(fd_);
    throw;
  }
  size_ = kAlign;
}

RawFrameWriter::~RawFrameWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RawFrameWriter::write(const FrameView& view, const FrameInfo& info) {
  validate(view);
  if (fd_ < 0) throw IoError("cannot write " + path_.string() + ": already closed");
  const std::size_t row_bytes = static_cast<std::size_t>(view.width) * view.bytes_per_pixel();
  const std::uint64_t payload = row_bytes * static_cast<std::size_t>(view.height);
  RecordHeader h{};
  h.magic = kRecordMagic;
  h.header_size = kAlign;  // a whole block, so the pixels start aligned
  h.format = view.format == PixelFormat::Mono8 ? 0 : 1;
  h.bit_depth = static_cast<std::uint8_t>(view.bit_depth);
  h.index = info.index;
  h.device_timestamp_ns = info.device_timestamp_ns;
  h.host_timestamp_ns = info.host_timestamp_ns;
  h.width = static_cast<std::uint32_t>(view.width);
  h.height = static_cast<std::uint32_t>(view.height);
  h.payload_size = payload;
  h.record_size = kAlign + round_up(payload);
  h.status = static_cast<std::uint8_t>(info.status);
  h.checksum = fnv1a(&h, offsetof(RecordHeader, checksum));
  std::memcpy(header_.get(), &h, sizeof h);
  RecordExposure e{};
  e.magic = kExposureMagic;
  e.exposure_us = info.exposure_us;
  e.gain_db = info.gain_db;
  e.checksum = fnv1a(&e, offsetof(RecordExposure, checksum));
  std::memcpy(header_.get() + sizeof h, &e, sizeof e);  // the rest of the block stays zero

  iovec iov[3];
  int count = 1;
  iov[0] = {header_.get(), kAlign};
  if (view.stride == static_cast<std::ptrdiff_t>(row_bytes) && aligned(view.data)) {
    // Whole blocks straight from the caller's buffer; the last partial one goes through tail_.
    const std::size_t whole = payload / kAlign * kAlign;
    const std::size_t rest = payload - whole;
    if (whole > 0) iov[count++] = {const_cast<std::uint8_t*>(view.data), whole};
    if (rest > 0) {
      std::memcpy(tail_.get(), view.data + whole, rest);
      std::memset(tail_.get() + rest, 0, kAlign - rest);
      iov[count++] = {tail_.get(), kAlign};
    }
  } else {
    // One pass over memory into a reused aligned buffer, zero-padded to a whole block.
    const std::size_t size = round_up(payload);
    if (staging_size_ < size) {
      staging_ = allocate_aligned(size);
      staging_size_ = size;
    }
    for (int v = 0; v < view.height; ++v) {
      std::memcpy(staging_.get() + v * row_bytes, view.data + v * view.stride, row_bytes);
    }
    std::memset(staging_.get() + payload, 0, size - payload);
    iov[count++] = {staging_.get(), size};
  }
  write_all(fd_, iov, count, path_, direct_);
  last_offset_ = size_ + kAlign;
  size_ += h.record_size;
  ++frames_;
}

void RawFrameWriter::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw IoError("cannot write " + path_.string() + ": " + errno_text());
}

RawFrameReader::RawFrameReader(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw IoError("cannot open " + path.string() + ": " + errno_text());
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    ::close(fd_);
    throw IoError("cannot stat " + path.string() + ": " + errno_text());
  }
  const auto file_size = static_cast<std::uint64_t>(st.st_size);
  FileHeader fh{};
  if (::pread(fd_, &fh, sizeof fh, 0) != static_cast<ssize_t>(sizeof fh) ||
      std::memcmp(fh.magic, kFileMagic, sizeof fh.magic) != 0 || fh.alignment == 0) {
    ::close(fd_);
    throw FormatError(path.string() + ": not an OmniProf raw frame container");
  }
  if (fh.header_size < sizeof fh || fh.header_size > file_size) {
    ::close(fd_);
    throw FormatError(fmt::format("{}: damaged file header (first record at byte {} of a {}-byte file)",
                                  path.string(), fh.header_size, file_size));
  }
  std::uint64_t offset = fh.header_size;
  while (offset < file_size) {
    RecordHeader h{};
    const bool whole =
        file_size - offset >= sizeof h &&
        ::pread(fd_, &h, sizeof h, static_cast<off_t>(offset)) == static_cast<ssize_t>(sizeof h);
    const bool valid = whole && h.magic == kRecordMagic &&
                       h.checksum == fnv1a(&h, offsetof(RecordHeader, checksum)) && h.format <= 1 &&
                       (h.format == 0 ? h.bit_depth == 8 : h.bit_depth > 8 && h.bit_depth <= 16) &&
                       h.width > 0 && h.height > 0 && h.width <= kMaxFrameSide && h.height <= kMaxFrameSide &&
                       h.payload_size == std::uint64_t{h.width} * h.height * (h.format + 1u) &&
                       h.header_size >= sizeof h && h.record_size >= h.header_size + h.payload_size;
    // The padding after the last record's pixels may be missing; the pixels may not.
    if (!valid || file_size - offset < h.header_size + h.payload_size) break;
    RawRecord r;
    r.header_offset = offset;
    r.offset = offset + h.header_size;
    r.payload_size = h.payload_size;
    r.info.index = h.index;
    r.info.device_timestamp_ns = h.device_timestamp_ns;
    r.info.host_timestamp_ns = h.host_timestamp_ns;
    r.info.status = h.status == 0 ? FrameStatus::Ok : FrameStatus::Incomplete;
    RecordExposure e{};
    if (h.header_size >= sizeof h + sizeof e &&
        ::pread(fd_, &e, sizeof e, static_cast<off_t>(offset + sizeof h)) == static_cast<ssize_t>(sizeof e) &&
        e.magic == kExposureMagic && e.checksum == fnv1a(&e, offsetof(RecordExposure, checksum))) {
      r.info.exposure_us = e.exposure_us;
      r.info.gain_db = e.gain_db;
    }
    r.width = static_cast<int>(h.width);
    r.height = static_cast<int>(h.height);
    r.format = h.format == 0 ? PixelFormat::Mono8 : PixelFormat::Mono16;
    r.bit_depth = h.bit_depth;
    records_.push_back(r);
    // The last record's padding may be missing: stop there rather than step past the end
    // (a huge record size would wrap the offset around).
    if (h.record_size >= file_size - offset) {
      offset = file_size;
      break;
    }
    offset += h.record_size;
  }
  trailing_bytes_ = offset < file_size ? file_size - offset : 0;
}

RawFrameReader::~RawFrameReader() {
  if (fd_ >= 0) ::close(fd_);
}

void RawFrameReader::read_pixels(std::size_t k, std::uint8_t* dst) const {
  const RawRecord& r = records_.at(k);
  read_exact(fd_, r.offset, r.payload_size, dst, path_, [k] { return fmt::format("frame {}", k); });
}

RawPixelReader::RawPixelReader(const std::filesystem::path& path) : path_(path) {
  // Direct reads too: the writer's pages are not in the page cache, and copying them
  // through it would cost what the direct write saved.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_DIRECT);
  if (fd_ < 0 && errno == EINVAL) fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw IoError("cannot open " + path.string() + ": " + errno_text());
}

RawPixelReader::~RawPixelReader() {
  if (fd_ >= 0) ::close(fd_);
}

const std::uint8_t* RawPixelReader::read(std::uint64_t offset, std::uint64_t size) {
  if (offset % kAlign != 0) {
    throw FormatError(
        fmt::format("{}: pixels at offset {} are not on a record boundary", path_.string(), offset));
  }
  // Whole blocks, as written: the record's padding is on disk.
  const std::size_t blocks = round_up(size);
  if (buffer_size_ < blocks) {
    buffer_ = allocate_aligned(blocks);
    buffer_size_ = blocks;
  }
  read_exact(fd_, offset, blocks, buffer_.get(), path_,
             [offset] { return fmt::format("the frame at offset {}", offset); });
  return buffer_.get();
}

}  // namespace omniprof
