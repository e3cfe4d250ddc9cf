// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Fuzz inputs for readers that take a path: the bytes written to a file under /dev/shm
// (named so the reader sees the extension it dispatches on), removed again afterwards.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace omniprof::fuzz {

class FuzzFile {
 public:
  FuzzFile(const std::uint8_t* data, std::size_t size, const std::string& name)
      : dir_(std::filesystem::path("/dev/shm") / ("omniprof-fuzz-" + std::to_string(getpid()))),
        path_(dir_ / name) {
    std::filesystem::create_directories(dir_);
    std::ofstream(path_, std::ios::binary)
        .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ~FuzzFile() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  FuzzFile(const FuzzFile&) = delete;
  FuzzFile& operator=(const FuzzFile&) = delete;
  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::filesystem::path path_;
};

}  // namespace omniprof::fuzz
