// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Writes a file under a temporary name in the same folder and renames it on
// commit, so a failed run never leaves a partial file under the requested name.
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace omniprof {

class AtomicFile {
 public:
  /// Opens `<dir>/.<name>.tmp-<pid>-<n>` for binary writing; throws IoError.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  ///< removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* handle() { return file_; }
  void write(const void* data, std::size_t size);  ///< throws IoError (disk full...)
  void write(std::string_view text) { write(text.data(), text.size()); }
  /// Flushes, closes and renames onto the target; throws IoError.
  void commit();
  const std::filesystem::path& target() const { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

/// Whole-file convenience wrapper around AtomicFile.
void write_file_atomically(const std::filesystem::path& target, std::string_view content);

/// Reads a whole regular file (not a device or FIFO); throws IoError naming it.
std::string read_text_file(const std::filesystem::path& path);

/// Throws IoError naming `target` when the folder it would be written in does not exist:
/// commands check every output this way before doing any work.
void check_output_folder(const std::filesystem::path& target);

/// `<parent>/.<name><tag>-<pid>` for `target` (made absolute, "out/" taken as "out"): a
/// name beside it, on its file system, that this process owns.
/// True when one of the paths is the other or lies inside it (made absolute, symlinks
/// resolved): an output that overlaps an input would delete or mix into what is being read.
bool paths_overlap(const std::filesystem::path& a, const std::filesystem::path& b);

std::filesystem::path sibling_path(const std::filesystem::path& target, const std::string& tag);

/// Removes the temporary files (and folders) of `target` (`.<name>.tmp-<pid>-<n>`) whose writing
/// process no longer exists: what a killed run (SIGKILL, power loss) left behind.
void remove_stale_temporaries(const std::filesystem::path& target);

}  // namespace omniprof
