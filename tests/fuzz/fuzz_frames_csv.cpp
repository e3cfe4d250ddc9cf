// SPDX-License-Identifier: BSD-3-Clause
// frames.csv: a dataset's frame table over three small PNG frames; every frame it indexes is
// decoded, or a FormatError names the file and the line.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/dataset_writer.hpp"

namespace {

constexpr int kWidth = 64, kHeight = 48;

/// sensor.json and frames/ written once (a DatasetWriter refuses a folder with a frames.csv),
/// removed at exit; each input replaces frames.csv only.
class Frames {
 public:
  Frames()
      : dir_(std::filesystem::path("/dev/shm") / ("omniprof-fuzz-frames-csv-" + std::to_string(getpid()))) {
    std::filesystem::remove_all(dir_);
    const std::vector<std::uint8_t> pixels(static_cast<std::size_t>(kWidth) * kHeight, 100);
    {
      omniprof::DatasetWriter writer(dir_, omniprof::default_sensor_config(kWidth, kHeight),
                                     {.format = omniprof::ImageFormat::Png});
      for (std::uint64_t k = 0; k < 3; ++k) {
        writer.write_frame({pixels.data(), kWidth, kHeight, kWidth, omniprof::PixelFormat::Mono8, 8},
                           {.index = k});
      }
    }
    std::filesystem::remove(dir_ / "frames.csv");
  }
  ~Frames() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  Frames(const Frames&) = delete;
  Frames& operator=(const Frames&) = delete;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Frames frames;
  std::ofstream(frames.dir() / "frames.csv", std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const omniprof::DatasetReader reader(frames.dir());
    omniprof::DecodeBuffer buffer;
    for (std::size_t k = 0; k < reader.size(); ++k) (void)reader.read(k, buffer);
  } catch (const omniprof::Error&) {
  }
  return 0;
}
