// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <optional>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {
std::string errno_text() { return std::strerror(errno); }

std::filesystem::path folder_of(const std::filesystem::path& target) {
  return target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
}

// The PID of `.<name>.tmp-<pid>-<n>` when `file` is a temporary of `name`.
std::optional<pid_t> temporary_owner(const std::string& file, const std::string& name) {
  const std::string prefix = "." + name + ".tmp-";
  if (file.rfind(prefix, 0) != 0) return std::nullopt;
  pid_t pid = 0;
  const char* first = file.data() + prefix.size();
  const char* last = file.data() + file.size();
  const auto [end, ec] = std::from_chars(first, last, pid);
  if (ec != std::errc() || end == last || *end != '-' || pid <= 0) return std::nullopt;
  return pid;
}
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
  // A directory opens and reads as empty, a device or FIFO (/dev/zero) has no end to read to:
  // only regular files, read up to the size they had when opened.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) throw IoError(path.string() + ": is a directory, not a file");
  if (!ec && !std::filesystem::is_regular_file(status)) {
    throw IoError("cannot read " + path.string() + ": not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open " + path.string() + ": " + errno_text());
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError("cannot read " + path.string() + ": " + ec.message());
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.bad()) throw IoError("cannot read " + path.string());
  text.resize(static_cast<std::size_t>(in.gcount()));
  return text;
}

bool paths_overlap(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto resolved = [](const std::filesystem::path& p) {
    std::filesystem::path r =
        std::filesystem::weakly_canonical(std::filesystem::absolute(p)).lexically_normal();
    return r.has_filename() ? r : r.parent_path();  // "x/" is "x"
  };
  const auto x = resolved(a), y = resolved(b);
  const auto prefix = [](const std::filesystem::path& inner, const std::filesystem::path& outer) {
    return std::mismatch(outer.begin(), outer.end(), inner.begin(), inner.end()).first == outer.end();
  };
  return prefix(x, y) || prefix(y, x);
}

void check_output_folder(const std::filesystem::path& target) {
  std::error_code ec;
  const std::filesystem::path folder = folder_of(target);
  if (!std::filesystem::is_directory(folder, ec)) {
    throw IoError("cannot write " + target.string() + ": the folder " + folder.string() + " does not exist");
  }
  if (::access(folder.c_str(), W_OK) != 0)
    throw IoError("cannot write " + target.string() + ": " + errno_text());
}

std::filesystem::path sibling_path(const std::filesystem::path& target, const std::string& tag) {
  std::filesystem::path normal = std::filesystem::absolute(target).lexically_normal();
  if (!normal.has_filename()) normal = normal.parent_path();
  std::string name = ".";  // built piecewise: GCC 12 warns falsely on a chained operator+
  name += normal.filename().string();
  name += tag + "-" + std::to_string(::getpid());
  return normal.parent_path() / name;
}

void remove_stale_temporaries(const std::filesystem::path& target) {
  const std::string name = target.filename().string();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder_of(target), ec)) {
    const auto pid = temporary_owner(entry.path().filename().string(), name);
    // kill(pid, 0) fails with ESRCH only when no such process exists (EPERM: it does).
    if (pid && ::kill(*pid, 0) != 0 && errno == ESRCH) std::filesystem::remove_all(entry.path(), ec);
  }
}

}  // namespace omniprof
