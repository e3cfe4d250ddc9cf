// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {
std::string errno_text() { return std::strerror(errno); }
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  static std::atomic<unsigned> counter{0};
  auto dir = target_.parent_path();
  if (dir.empty()) dir = ".";
  std::string name = ".";  // built piecewise: GCC 12 warns falsely on a chained operator+
  name += target_.filename().string();
  name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  temp_ = dir / name;
  file_ = std::fopen(temp_.c_str(), "w+b");  // readable too: a writer may make a pass over what it wrote
  if (file_ == nullptr) {
    throw IoError("cannot write " + target_.string() + ": " + errno_text());
  }
  // Large buffer: the cloud writers emit many small records.
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::write(const void* data, std::size_t size) {
  if (size != 0 && std::fwrite(data, 1, size, file_) != size) {
    throw IoError("cannot write " + target_.string() + ": " + errno_text());
  }
}

void AtomicFile::commit() {
  const bool flushed = std::fflush(file_) == 0;
  const int close_status = std::fclose(file_);
  file_ = nullptr;
  if (!flushed || close_status != 0) {
    throw IoError("cannot write " + target_.string() + ": " + errno_text());
  }
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) throw IoError("cannot rename onto " + target_.string() + ": " + ec.message());
  committed_ = true;
}

void write_file_atomically(const std::filesystem::path& target, std::string_view content) {
  AtomicFile file(target);
  file.write(content);
  file.commit();
}

std::string read_text_file(const std::filesystem::path& path) {
  // A directory opens and reads as empty: say what it is, not "empty file".
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path.string() + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open " + path.string() + ": " + errno_text());
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError("cannot read " + path.string());
  return buffer.str();
}

}  // namespace omniprof
