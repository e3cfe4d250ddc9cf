// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/dataset_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/io/sensor_file.hpp"

namespace omniprof {
namespace {

namespace fs = std::filesystem;

const char* extension(ImageFormat f) {
  switch (f) {
    case ImageFormat::Pgm:
      return ".pgm";
    case ImageFormat::Tiff:
      return ".tiff";
    default:
      return ".png";
  }
}

}  // namespace

bool holds_dataset(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir / "frames.csv", ec) || fs::exists(dir / "frames.raw", ec)) return true;
  return fs::is_directory(dir / "frames", ec) && !fs::is_empty(dir / "frames", ec);
}

void DatasetWriter::set_aside_old_dataset() {
  // The whole old dataset goes (a frame_poses.csv, truth.json or cloud of it would be taken
  // for the new one's). It waits beside the folder until close(), so a killed capture
  // leaves it whole; only a new dataset that cannot be created at all puts it back.
  std::error_code ec;
  if (!fs::is_symlink(dir_, ec)) {
    replaced_ = sibling_path(dir_, ".replaced");
    fs::rename(dir_, replaced_, ec);
    if (!ec) return;
  }
  // A mount point, the working directory or a link: emptied in place instead.
  replaced_.clear();
  for (auto it = fs::directory_iterator(dir_, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    fs::remove_all(it->path(), ec);
    if (ec) break;
  }
  if (ec) throw IoError("cannot empty " + dir_.string() + " to overwrite it: " + ec.message());
}

void DatasetWriter::settle_old_dataset(bool put_back) noexcept {
  if (replaced_.empty()) return;
  std::error_code ec;
  if (!put_back) {
    fs::remove_all(replaced_, ec);
  } else if (fs::remove_all(dir_, ec), !ec) {
    fs::rename(replaced_, dir_, ec);
  }
  replaced_.clear();
}

DatasetWriter::DatasetWriter(fs::path dir, const SensorConfig& sensor, DatasetWriterOptions options)
    : dir_(std::move(dir)), sensor_(sensor), options_(options) {
  validate(sensor_);
  if (options_.png_compression < 0 || options_.png_compression > 9) {
    throw ConfigError("png_compression", "must be between 0 and 9");
  }
  if (holds_dataset(dir_)) {
    if (!options_.overwrite) {
      throw IoError(dir_.string() + " already holds a dataset (choose another folder or overwrite it)");
    }
    set_aside_old_dataset();
  }
  try {
    create_files();
  } catch (...) {
    raw_.reset();
    settle_old_dataset(true);  // no new dataset at all: the old one comes back
    throw;
  }
}

void DatasetWriter::create_files() {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw IoError("cannot create dataset folder " + dir_.string() + ": " + ec.message());
  save_sensor_config(sensor_, dir_ / "sensor.json");
  if (options_.format == ImageFormat::Raw) {
    raw_ = std::make_unique<RawFrameWriter>(raw_path());
  } else {
    fs::create_directories(dir_ / "frames", ec);
    if (ec) throw IoError("cannot create " + (dir_ / "frames").string() + ": " + ec.message());
  }
  csv_ = std::fopen((dir_ / "frames.csv").c_str(), "wb");
  if (csv_ == nullptr)
    throw IoError("cannot create " + (dir_ / "frames.csv").string() + ": " + std::strerror(errno));
  std::fputs(options_.exposure_columns
                 ? "index,timestamp_ns,exposure_us,gain_db,host_timestamp_ns,status,bit_depth\n"
                 : "index,timestamp_ns,host_timestamp_ns,status,bit_depth\n",
             csv_);
  std::fflush(csv_);
}

DatasetWriter::~DatasetWriter() {
  try {
    close();
  } catch (const Error&) {
    // A destructor cannot report; what was flushed before stays consistent.
  }
}

void DatasetWriter::write_frame(const FrameView& view, const FrameInfo& info) {
  validate(view);
  if (csv_ == nullptr) throw IoError("cannot write to " + dir_.string() + ": the dataset is closed");
  if (view.width != sensor_.camera.width || view.height != sensor_.camera.height) {
    throw ConfigError("camera.width",
                      fmt::format("frame is {} x {} but the sensor file says {} x {}", view.width,
                                  view.height, sensor_.camera.width, sensor_.camera.height));
  }
  if (sensor_.camera.bit_depth != 0 && view.bit_depth != sensor_.camera.bit_depth) {
    throw ConfigError("camera.bit_depth", fmt::format("frame has {} bits but the sensor file says {}",
                                                      view.bit_depth, sensor_.camera.bit_depth));
  }
  if (raw_) {
    raw_->write(view, info);
  } else {
    const cv::Mat image(view.height, view.width, view.format == PixelFormat::Mono8 ? CV_8UC1 : CV_16UC1,
                        const_cast<std::uint8_t*>(view.data), static_cast<std::size_t>(view.stride));
    std::vector<int> params;
    if (options_.format == ImageFormat::Png) params = {cv::IMWRITE_PNG_COMPRESSION, options_.png_compression};
    const char* ext = extension(options_.format);
    if (!cv::imencode(ext, image, encoded_, params)) {
      throw IoError("cannot encode frame " + std::to_string(frames_) + " as " + std::string(ext + 1));
    }
    // Renamed into place whole, so a reader never sees half an image.
    write_file_atomically(dir_ / "frames" / fmt::format("{:08}{}", frames_, ext),
                          std::string_view(reinterpret_cast<const char*>(encoded_.data()), encoded_.size()));
  }
  const char* status = info.status == FrameStatus::Ok ? "ok" : "incomplete";
  const auto index = static_cast<unsigned long long>(info.index);
  const auto device_ns = static_cast<long long>(info.device_timestamp_ns);
  const auto host_ns = static_cast<long long>(info.host_timestamp_ns);
  const int written =
      options_.exposure_columns
          ? std::fprintf(csv_, "%llu,%lld,%.10g,%.6g,%lld,%s,%d\n", index, device_ns, info.exposure_us,
                         info.gain_db, host_ns, status, view.bit_depth)
          : std::fprintf(csv_, "%llu,%lld,%lld,%s,%d\n", index, device_ns, host_ns, status, view.bit_depth);
  if (written < 0 || std::fflush(csv_) != 0) {
    throw IoError("cannot write " + (dir_ / "frames.csv").string() + ": " + std::strerror(errno));
  }
  ++frames_;
}

void DatasetWriter::write_odometry(std::span<const PoseSample> samples) {
  write_odometry_csv(dir_ / "odometry.csv", samples);
}

std::optional<std::uint64_t> DatasetWriter::last_raw_offset() const {
  if (!raw_ || raw_->frames() == 0) return std::nullopt;
  return raw_->last_offset();
}

void DatasetWriter::close() {
  std::FILE* csv = csv_;
  csv_ = nullptr;
  if (raw_) {
    auto raw = std::move(raw_);
    raw->close();
  }
  const bool closed = csv == nullptr || std::fclose(csv) == 0;
  // Even without a frame: the caller may still write its files (lasers.json, frame_poses.csv)
  // into the folder, which must then be the new dataset's.
  settle_old_dataset(false);
  if (!closed) throw IoError("cannot write " + (dir_ / "frames.csv").string() + ": " + std::strerror(errno));
}

}  // namespace omniprof
