#include "omniprof/raw_frames.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstring>
#include <fmt/format.h>

#include "omniprof/errors.hpp"

namespace omniprof {
namespace {

static_assert(std::endian::native == std::endian::little, "the container is little endian");

constexpr std::uint64_t kAlign = 4096;
constexpr char kFileMagic[16] = "OMNIPROF-RAW/1\n";
constexpr std::uint32_t kRecordMagic = 0x5246504F;  // "OPFR"

struct FileHeader {
  char magic[16];
  std::uint32_t header_size;  // offset of the first record
  std::uint32_t alignment;    // records start at multiples of this
};

struct RecordHeader {
  std::uint32_t magic;
  std::uint16_t header_size;
  std::uint8_t format;     // 0 Mono8, 1 Mono16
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

std::uint32_t fnv1a(const void* data, std::size_t size) {
  std::uint32_t h = 2166136261u;
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 16777619u;
  return h;
}

std::uint64_t round_up(std::uint64_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

std::string errno_text() { return std::strerror(errno); }

// Writes every iovec, resuming after partial writes and EINTR.
void write_all(int fd, iovec* iov, int count, const std::filesystem::path& path) {
  while (count > 0) {
    const ssize_t n = ::writev(fd, iov, count);
    if (n < 0) {
      if (errno == EINTR) continue;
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

const std::uint8_t kZeros[kAlign] = {};

}  // namespace

RawFrameWriter::RawFrameWriter(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError("cannot create " + path.string() + ": " + errno_text());
  std::vector<std::uint8_t> header(kAlign, 0);
  FileHeader fh{};
  std::memcpy(fh.magic, kFileMagic, sizeof fh.magic);
  fh.header_size = kAlign;
  fh.alignment = kAlign;
  std::memcpy(header.data(), &fh, sizeof fh);
  iovec iov{header.data(), header.size()};
  try {
    write_all(fd_, &iov, 1, path_);
  } catch (...) {
    ::close(fd_);
    throw;
  }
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
  h.header_size = sizeof(RecordHeader);
  h.format = view.format == PixelFormat::Mono8 ? 0 : 1;
  h.bit_depth = static_cast<std::uint8_t>(view.bit_depth);
  h.index = info.index;
  h.device_timestamp_ns = info.device_timestamp_ns;
  h.host_timestamp_ns = info.host_timestamp_ns;
  h.width = static_cast<std::uint32_t>(view.width);
  h.height = static_cast<std::uint32_t>(view.height);
  h.payload_size = payload;
  h.record_size = round_up(sizeof(RecordHeader) + payload);
  h.status = static_cast<std::uint8_t>(info.status);
  h.checksum = fnv1a(&h, offsetof(RecordHeader, checksum));

  const std::size_t padding = h.record_size - sizeof(RecordHeader) - payload;
  iovec iov[3];
  iov[0] = {&h, sizeof h};
  if (view.stride == static_cast<std::ptrdiff_t>(row_bytes)) {
    iov[1] = {const_cast<std::uint8_t*>(view.data), payload};
  } else {
    // Packed rows keep the record layout simple; the copy is one pass over memory.
    staging_.resize(payload);
    for (int v = 0; v < view.height; ++v) {
      std::memcpy(staging_.data() + v * row_bytes, view.data + v * view.stride, row_bytes);
    }
    iov[1] = {staging_.data(), payload};
  }
  iov[2] = {const_cast<std::uint8_t*>(kZeros), padding};
  write_all(fd_, iov, padding > 0 ? 3 : 2, path_);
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
  std::uint64_t offset = fh.header_size;
  while (offset < file_size) {
    RecordHeader h{};
    const bool whole = file_size - offset >= sizeof h &&
                       ::pread(fd_, &h, sizeof h, static_cast<off_t>(offset)) == static_cast<ssize_t>(sizeof h);
    const bool valid = whole && h.magic == kRecordMagic && h.checksum == fnv1a(&h, offsetof(RecordHeader, checksum)) &&
                       h.format <= 1 && (h.format == 0 ? h.bit_depth == 8 : h.bit_depth > 8 && h.bit_depth <= 16) &&
                       h.width > 0 && h.height > 0 &&
                       h.payload_size == std::uint64_t{h.width} * h.height * (h.format + 1u) &&
                       h.record_size >= sizeof h + h.payload_size;
    // The padding after the last record's pixels may be missing; the pixels may not.
    if (!valid || file_size - offset < sizeof h + h.payload_size) break;
    RawRecord r;
    r.offset = offset + h.header_size;
    r.payload_size = h.payload_size;
    r.info.index = h.index;
    r.info.device_timestamp_ns = h.device_timestamp_ns;
    r.info.host_timestamp_ns = h.host_timestamp_ns;
    r.info.status = h.status == 0 ? FrameStatus::Ok : FrameStatus::Incomplete;
    r.width = static_cast<int>(h.width);
    r.height = static_cast<int>(h.height);
    r.format = h.format == 0 ? PixelFormat::Mono8 : PixelFormat::Mono16;
    r.bit_depth = h.bit_depth;
    records_.push_back(r);
    offset += h.record_size;
  }
  trailing_bytes_ = offset < file_size ? file_size - offset : 0;
}

RawFrameReader::~RawFrameReader() {
  if (fd_ >= 0) ::close(fd_);
}

void RawFrameReader::read_pixels(std::size_t k, std::uint8_t* dst) const {
  const RawRecord& r = records_.at(k);
  std::uint64_t done = 0;
  while (done < r.payload_size) {
    const ssize_t n = ::pread(fd_, dst + done, r.payload_size - done, static_cast<off_t>(r.offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw FormatError(fmt::format("{}: frame {} is cut short ({} of {} bytes)", path_.string(), k, done,
                                    r.payload_size));
    }
    done += static_cast<std::uint64_t>(n);
  }
}

}  // namespace omniprof
