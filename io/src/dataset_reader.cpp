// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/io/dataset_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <opencv2/core.hpp>
#include <unordered_set>

#include "config_reader.hpp"
#include "csv.hpp"
#include "image_decode.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/io/sensor_file.hpp"

namespace omniprof {
namespace fs = std::filesystem;

struct DecodeBuffer::Impl {
  std::vector<unsigned char> bytes;  // the encoded file
  cv::Mat image;                     // decoded pixels
  std::vector<std::uint8_t> raw;     // pixels from frames.raw
};

DecodeBuffer::DecodeBuffer() : impl_(std::make_unique<Impl>()) {}
DecodeBuffer::~DecodeBuffer() = default;

namespace {

constexpr std::int64_t kDefaultFramePeriodNs = 1'000'000'000 / 25;  // docs/formats.md

bool is_image_name(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".pgm" || ext == ".tif" || ext == ".tiff";
}

SensorConfig load_dataset_sensor(const fs::path& dir, const DatasetReaderOptions& options) {
  if (options.sensor_config) return *options.sensor_config;
  if (options.sensor) return load_sensor_config(*options.sensor);
  for (const char* name : {"sensor.json", "sensor.yaml"}) {
    if (fs::exists(dir / name)) return load_sensor_config(dir / name);
  }
  throw IoError(dir.string() + " has no sensor.json (give the sensor file with --sensor)");
}

}  // namespace

DatasetReader::DatasetReader(fs::path dir, DatasetReaderOptions options) : dir_(std::move(dir)) {
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) throw IoError("dataset folder " + dir_.string() + " does not exist");
  sensor_ = load_dataset_sensor(dir_, options);
  if (options.odometry) {
    odometry_ = std::move(*options.odometry);
  } else if (fs::exists(dir_ / "odometry.csv")) {
    odometry_ = read_odometry_csv(dir_ / "odometry.csv");
  }

  if (fs::exists(dir_ / "frames.raw")) {
    raw_ = std::make_unique<RawFrameReader>(dir_ / "frames.raw");
    for (const auto& r : raw_->records()) {
      infos_.push_back(r.info);
      bit_depths_.push_back(r.bit_depth);
    }
    ignored_tail_ = raw_->trailing_bytes();
  } else {
    if (fs::is_directory(dir_ / "frames", ec)) {
      for (const auto& entry : fs::directory_iterator(dir_ / "frames")) {
        const auto name = entry.path().filename().string();
        if (name.empty() || name.front() == '.' || !is_image_name(entry.path())) continue;
        // An image's name on something else is a damaged dataset, not a frame to skip: skipped,
        // the error would name the frame after it.
        if (!entry.is_regular_file()) {
          throw FormatError(fmt::format("{}: {}, not an image file", entry.path().string(),
                                        entry.is_directory() ? "is a directory" : "is not a regular file"));
        }
        images_.push_back(entry.path());
      }
      std::sort(images_.begin(), images_.end(), [](const fs::path& a, const fs::path& b) {
        return a.filename().string() < b.filename().string();
      });
    }
    if (fs::exists(dir_ / "frames.csv")) {
      detail::CsvReader csv(dir_ / "frames.csv");
      std::vector<std::string_view> f;
      if (!csv.next(f) || f.size() < 2 || f[0] != "index" || f[1] != "timestamp_ns") {
        throw FormatError((dir_ / "frames.csv").string() + ":1: header must start with index,timestamp_ns");
      }
      int host_col = -1, status_col = -1, depth_col = -1, exposure_col = -1, gain_col = -1;
      for (std::size_t i = 2; i < f.size(); ++i) {
        if (f[i] == "host_timestamp_ns") host_col = static_cast<int>(i);
        if (f[i] == "status") status_col = static_cast<int>(i);
        if (f[i] == "bit_depth") depth_col = static_cast<int>(i);
        if (f[i] == "exposure_us") exposure_col = static_cast<int>(i);
        if (f[i] == "gain_db") gain_col = static_cast<int>(i);
      }
      const std::size_t columns = f.size();
      while (csv.next(f)) {
        if (f.size() != columns) {
          csv.fail(fmt::format("expected {} fields like the header, got {}", columns, f.size()));
        }
        if (infos_.size() == images_.size()) {
          csv.fail(fmt::format("frame {} has no image in {} (it holds {})", infos_.size(),
                               (dir_ / "frames").string(), images_.size()));
        }
        FrameInfo info;
        const auto index = csv.integer(f[0], "index");
        if (index < 0) csv.fail("index must not be negative");
        info.index = static_cast<std::uint64_t>(index);
        info.device_timestamp_ns = csv.integer(f[1], "timestamp_ns");
        if (host_col >= 0) info.host_timestamp_ns = csv.integer(f[host_col], "host_timestamp_ns");
        if (exposure_col >= 0) {
          info.exposure_us = csv.number(f[exposure_col], "exposure_us");
          if (!(info.exposure_us >= 0)) csv.fail("exposure_us must not be negative");
        }
        if (gain_col >= 0) info.gain_db = csv.number(f[gain_col], "gain_db");
        if (status_col >= 0) {
          if (f[status_col] == "ok") {
            info.status = FrameStatus::Ok;
          } else if (f[status_col] == "incomplete") {
            info.status = FrameStatus::Incomplete;
          } else {
            csv.fail("status '" + std::string(f[status_col]) + "' is neither ok nor incomplete");
          }
        }
        int depth = 0;
        if (depth_col >= 0) {
          depth = static_cast<int>(csv.integer(f[depth_col], "bit_depth"));
          if (depth < 8 || depth > 16) csv.fail("bit_depth must be between 8 and 16");
        }
        infos_.push_back(info);
        bit_depths_.push_back(depth);
      }
      // An image without its row: the recording stopped between the two.
      ignored_tail_ = images_.size() - infos_.size();
      images_.resize(infos_.size());
    } else {
      for (std::size_t k = 0; k < images_.size(); ++k) {
        FrameInfo info;
        info.index = k;
        info.device_timestamp_ns = static_cast<std::int64_t>(k) * kDefaultFramePeriodNs;
        infos_.push_back(info);
        bit_depths_.push_back(0);
      }
    }
  }
  if (infos_.empty()) {
    throw FormatError("dataset " + dir_.string() + " holds no frames (no images in frames/, no frames.raw)");
  }
  if (fs::exists(dir_ / "frame_poses.csv")) read_frame_poses();
}

// frame_poses.csv of a capture with live odometry: only the frames matched then are posed.
void DatasetReader::read_frame_poses() {
  detail::CsvReader csv(dir_ / "frame_poses.csv");
  std::vector<std::string_view> f;
  if (!csv.next(f) || f.size() < 4 || f[0] != "index" || f[3] != "odometry") {
    csv.fail("header must start with index,timestamp_ns,host_timestamp_ns,odometry");
  }
  const std::size_t columns = f.size();
  std::unordered_set<std::uint64_t> matched;
  while (csv.next(f)) {
    if (f.size() != columns)
      csv.fail(fmt::format("expected {} fields like the header, got {}", columns, f.size()));
    const auto index = csv.integer(f[0], "index");
    if (index < 0) csv.fail("index must not be negative");
    if (f[3] == "matched") {
      matched.insert(static_cast<std::uint64_t>(index));
    } else if (f[3] != "unsynchronised" && f[3] != "not_yet" && f[3] != "too_old") {
      csv.fail("odometry '" + std::string(f[3]) + "' is not matched, unsynchronised, not_yet or too_old");
    }
  }
  pose_flagged_.resize(infos_.size());
  for (std::size_t k = 0; k < infos_.size(); ++k) pose_flagged_[k] = matched.count(infos_[k].index) == 0;
}

DatasetReader::~DatasetReader() = default;

fs::path DatasetReader::frame_file(std::size_t k) const { return raw_ ? raw_->path() : images_.at(k); }

FrameView DatasetReader::read(std::size_t k, DecodeBuffer& buffer) const {
  auto& b = buffer.impl();
  const auto& cam = sensor_.camera;
  FrameView view;
  std::string name;
  int recorded_depth = bit_depths_.at(k);
  if (raw_) {
    const RawRecord& r = raw_->records()[k];
    name = fmt::format("{} (frame {})", raw_->path().string(), k);
    b.raw.resize(r.payload_size);
    raw_->read_pixels(k, b.raw.data());
    view = {b.raw.data(), r.width,    r.height, static_cast<std::ptrdiff_t>(r.payload_size / r.height),
            r.format,     r.bit_depth};
  } else {
    const fs::path& path = images_[k];
    name = path.string();
    image_decode::read_file(path, b.bytes);
    image_decode::decode_grey(name, b.bytes, b.image,
                              image_decode::ImageSize{static_cast<std::uint32_t>(cam.width),
                                                      static_cast<std::uint32_t>(cam.height)});
    const bool eight = b.image.depth() == CV_8U;
    if (eight && recorded_depth > 8) {
      throw FormatError(
          fmt::format("{}: is an 8-bit image but frames.csv gives bit_depth {}", name, recorded_depth));
    }
    if (!eight && recorded_depth == 8) {
      throw FormatError(name + ": is a 16-bit image but frames.csv gives bit_depth 8");
    }
    const int depth = eight ? 8 : (recorded_depth != 0 ? recorded_depth : 16);
    view = {b.image.data,
            b.image.cols,
            b.image.rows,
            static_cast<std::ptrdiff_t>(b.image.step[0]),
            eight ? PixelFormat::Mono8 : PixelFormat::Mono16,
            depth};
  }
  if (view.width != cam.width || view.height != cam.height) {
    throw FormatError(fmt::format("{}: image is {} x {} but the sensor file says {} x {}", name, view.width,
                                  view.height, cam.width, cam.height));
  }
  if (cam.bit_depth != 0 && view.bit_depth != cam.bit_depth) {
    throw FormatError(
        fmt::format("{}: image has {} significant bits but the sensor file says camera.bit_depth {}", name,
                    view.bit_depth, cam.bit_depth));
  }
  if (view.format == PixelFormat::Mono16 && view.bit_depth < 16) {
    const cv::Mat pixels(view.height, view.width, CV_16UC1, const_cast<std::uint8_t*>(view.data),
                         static_cast<std::size_t>(view.stride));
    double max_value = 0;
    cv::minMaxLoc(pixels, nullptr, &max_value);
    if (max_value > view.max_value()) {
      throw FormatError(fmt::format("{}: pixel value {} does not fit its {} significant bits", name,
                                    max_value, view.bit_depth));
    }
  }
  return view;
}

FetchResult DatasetReader::next(std::chrono::milliseconds) {
  if (cursor_ >= infos_.size()) return {FetchStatus::EndOfStream, {}};
  DecodeBuffer* buffer = nullptr;
  {
    const std::lock_guard lock(pool_mutex_);
    if (free_.empty()) {
      pool_.push_back(std::make_unique<DecodeBuffer>());
      free_.reserve(pool_.size());  // release() never has to grow it
      free_.push_back(pool_.back().get());
    }
    buffer = free_.back();
    free_.pop_back();
  }
  FrameView view;
  try {
    view = read(cursor_, *buffer);
  } catch (...) {
    release(buffer);
    throw;
  }
  const FrameInfo& info = infos_[cursor_++];
  ++(info.status == FrameStatus::Ok ? counters_.completed : counters_.incomplete);
  return {FetchStatus::Frame, Frame(view, info, this, buffer)};
}

void DatasetReader::release(void* buffer) noexcept {
  const std::lock_guard lock(pool_mutex_);
  free_.push_back(static_cast<DecodeBuffer*>(buffer));
}

void register_replay_source() {
  register_source_scheme("replay", [](const std::string& rest, const SourceOptions& options) {
    const nlohmann::json doc = ConfigNode::options_document(options);
    const ConfigNode query(doc, "", ConfigNode::Scalars::Text);
    query.expect_keys({"sensor"}, "replay: option");
    DatasetReaderOptions o;
    if (const auto sensor = query.find("sensor")) o.sensor = sensor->string();
    return std::make_unique<DatasetReader>(rest, o);
  });
}

}  // namespace omniprof
