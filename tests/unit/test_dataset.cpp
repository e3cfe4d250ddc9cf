// SPDX-License-Identifier: BSD-3-Clause
// Dataset writer and reader: every frame layout, frames.csv forms, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/dataset_writer.hpp"
#include "omniprof/io/image_file.hpp"
#include "omniprof/io/raw_frames.hpp"
#include "omniprof/io/sensor_file.hpp"

namespace fs = std::filesystem;
using namespace omniprof;
using ::testing::HasSubstr;

namespace {

// open_source() knows the schemes a program registers.
const bool kSchemesRegistered = (register_replay_source(), true);

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("omniprof-dataset-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

constexpr int kW = 64;
constexpr int kH = 48;

SensorConfig small_sensor() { return default_sensor_config(kW, kH); }

// A frame whose pixels encode (u, v, k) so that any mix-up shows.
std::vector<std::uint8_t> make_pixels(int k, int bytes, int max_value) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(kW) * kH * bytes);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const int value = (u * 7 + v * 13 + k * 31) % (max_value + 1);
      const std::size_t i = static_cast<std::size_t>(v) * kW + u;
      if (bytes == 1) {
        px[i] = static_cast<std::uint8_t>(value);
      } else {
        reinterpret_cast<std::uint16_t*>(px.data())[i] = static_cast<std::uint16_t>(value);
      }
    }
  }
  return px;
}

FrameView view_of(const std::vector<std::uint8_t>& px, int bit_depth) {
  const bool eight = bit_depth == 8;
  return {px.data(), kW, kH, kW * (eight ? 1 : 2), eight ? PixelFormat::Mono8 : PixelFormat::Mono16,
          bit_depth};
}

void write_dataset(const fs::path& dir, ImageFormat format, int bit_depth, int frames,
                   SensorConfig sensor = small_sensor()) {
  DatasetWriter writer(dir, sensor, {.format = format});
  for (int k = 0; k < frames; ++k) {
    const auto px = make_pixels(k, bit_depth == 8 ? 1 : 2, (1 << bit_depth) - 1);
    FrameInfo info{.index = static_cast<std::uint64_t>(10 + 2 * k),
                   .device_timestamp_ns = 1'000'000 * (k + 1),
                   .host_timestamp_ns = 5'000'000 * (k + 1),
                   .status = k == 1 ? FrameStatus::Incomplete : FrameStatus::Ok};
    writer.write_frame(view_of(px, bit_depth), info);
  }
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

struct Layout {
  ImageFormat format;
  int bit_depth;
};

class DatasetRoundTrip : public ::testing::TestWithParam<Layout> {};

TEST_P(DatasetRoundTrip, PixelsAndFrameInfoSurvive) {
  TempDir tmp;
  const auto [format, depth] = GetParam();
  write_dataset(tmp.path(), format, depth, 3);
  DatasetReader reader(tmp.path());
  ASSERT_EQ(reader.size(), 3u);
  EXPECT_EQ(reader.raw_container(), format == ImageFormat::Raw);
  DecodeBuffer buffer;
  for (int k = 0; k < 3; ++k) {
    const FrameView view = reader.read(k, buffer);
    EXPECT_EQ(view.bit_depth, depth);
    const auto expected = make_pixels(k, depth == 8 ? 1 : 2, (1 << depth) - 1);
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u)
        ASSERT_EQ(view.at(u, v), view_of(expected, depth).at(u, v)) << u << "," << v;
    }
    EXPECT_EQ(reader.info(k).index, 10u + 2 * k);
    EXPECT_EQ(reader.info(k).device_timestamp_ns, 1'000'000 * (k + 1));
    EXPECT_EQ(reader.info(k).host_timestamp_ns, 5'000'000 * (k + 1));
    EXPECT_EQ(reader.info(k).status, k == 1 ? FrameStatus::Incomplete : FrameStatus::Ok);
  }
  EXPECT_EQ(reader.ignored_tail(), 0u);
}

TEST(DatasetReader, ReplayRefusesUnknownOptions) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Pgm, 8, 2);
  try {
    open_source("replay:" + tmp.path().string() + "?bogus=1");
    FAIL() << "replay: opened with an unknown option";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "bogus");
    EXPECT_NE(std::string(e.what()).find("replay:"), std::string::npos) << e.what();
  }
  try {
    open_source("replay:" + tmp.path().string() + "?sensr=x.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'sensor'?"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(
      open_source("replay:" + tmp.path().string() + "?sensor=" + (tmp.path() / "sensor.json").string()));
}

INSTANTIATE_TEST_SUITE_P(Layouts, DatasetRoundTrip,
                         ::testing::Values(Layout{ImageFormat::Png, 8}, Layout{ImageFormat::Png, 12},
                                           Layout{ImageFormat::Pgm, 8}, Layout{ImageFormat::Pgm, 16},
                                           Layout{ImageFormat::Tiff, 8}, Layout{ImageFormat::Tiff, 10},
                                           Layout{ImageFormat::Raw, 8}, Layout{ImageFormat::Raw, 12}));

TEST(DatasetReader, ReplaySourceIteratesInOrder) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Pgm, 8, 4);
  auto source = open_source("replay:" + tmp.path().string());
  std::vector<std::uint64_t> indices;
  for (Frame& frame : *source) {
    indices.push_back(frame.info().index);
    EXPECT_EQ(frame.view().width, kW);
  }
  EXPECT_THAT(indices, ::testing::ElementsAre(10u, 12u, 14u, 16u));
  EXPECT_EQ(source->counters().completed + source->counters().incomplete, 4u);
}

TEST(DatasetReader, WithoutFramesCsvUsesNameOrderAt25Hz) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 3);
  fs::remove(tmp.path() / "frames.csv");
  // Names, not directory order, decide: rename so that the order is reversed.
  fs::rename(tmp.path() / "frames/00000000.png", tmp.path() / "frames/c.png");
  fs::rename(tmp.path() / "frames/00000002.png", tmp.path() / "frames/a.png");
  fs::rename(tmp.path() / "frames/00000001.png", tmp.path() / "frames/b.png");
  DatasetReader reader(tmp.path());
  ASSERT_EQ(reader.size(), 3u);
  EXPECT_EQ(reader.info(2).device_timestamp_ns, 80'000'000);
  EXPECT_EQ(reader.frame_file(0).filename(), "a.png");
  DecodeBuffer buffer;
  EXPECT_EQ(reader.read(0, buffer).at(0, 0), make_pixels(2, 1, 255)[0]);
}

TEST(DatasetReader, AcceptsTheTwoColumnFramesCsv) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 2);
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns\n0,100\n1,200\n");
  DatasetReader reader(tmp.path());
  ASSERT_EQ(reader.size(), 2u);
  EXPECT_EQ(reader.info(1).device_timestamp_ns, 200);
}

// The exposure each frame was taken with: frames.csv's third column and the raw record.
TEST(DatasetWriter, ExposureColumnsRoundTripInEveryFormat) {
  for (const ImageFormat format : {ImageFormat::Png, ImageFormat::Raw}) {
    TempDir tmp;
    {
      DatasetWriter writer(tmp.path(), small_sensor(), {.format = format, .exposure_columns = true});
      const auto px = make_pixels(0, 1, 255);
      for (int k = 0; k < 2; ++k) {
        FrameInfo info{.index = static_cast<std::uint64_t>(k), .device_timestamp_ns = 100 * (k + 1)};
        info.exposure_us = 250.5 * (k + 1);
        info.gain_db = 3.0 * k;
        writer.write_frame(view_of(px, 8), info);
      }
    }
    std::ifstream csv(tmp.path() / "frames.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header.rfind("index,timestamp_ns,exposure_us,gain_db,", 0), 0u) << header;
    DatasetReader reader(tmp.path());
    ASSERT_EQ(reader.size(), 2u);
    EXPECT_DOUBLE_EQ(reader.info(1).exposure_us, 501);
    EXPECT_DOUBLE_EQ(reader.info(1).gain_db, 3);
    EXPECT_DOUBLE_EQ(reader.info(0).exposure_us, 250.5);
  }
}

TEST(DatasetReader, ThreeColumnFramesCsvGivesExposure) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 2);
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns,exposure_us\n0,100,800\n1,200,400.5\n");
  DatasetReader reader(tmp.path());
  EXPECT_DOUBLE_EQ(reader.info(1).exposure_us, 400.5);
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns,exposure_us\n0,100,-3\n1,200,1\n");
  EXPECT_NE(error_of([&] { DatasetReader r(tmp.path()); }).find("exposure_us"), std::string::npos);
  // Datasets without the column read as before, exposure unknown.
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns\n0,100\n1,200\n");
  EXPECT_EQ(DatasetReader(tmp.path()).info(0).exposure_us, 0);
}

TEST(DatasetReader, ImageWithoutRowIsIgnoredAndCounted) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 3);
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns\n0,100\n1,200\n");
  DatasetReader reader(tmp.path());
  EXPECT_EQ(reader.size(), 2u);
  EXPECT_EQ(reader.ignored_tail(), 1u);
}

TEST(DatasetReader, RowWithoutImageIsAnErrorNamingTheLine) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 1);
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns\n0,100\n1,200\n");
  EXPECT_THAT(error_of([&] { DatasetReader r(tmp.path()); }), HasSubstr("frames.csv:3:"));
}

TEST(DatasetReader, MalformedFramesCsvRowNamesFileAndLine) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 2);
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns\n0,100\n1,2x0\n");
  EXPECT_THAT(error_of([&] { DatasetReader r(tmp.path()); }), HasSubstr("frames.csv:3: timestamp_ns '2x0'"));
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns\n0,100,7\n");
  EXPECT_THAT(error_of([&] { DatasetReader r(tmp.path()); }), HasSubstr("frames.csv:2: expected 2 fields"));
}

// frame_poses.csv of a live-odometry capture: frames not matched then have no pose.
TEST(DatasetReader, FramesTheLiveOdometryFlaggedHaveNoPose) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 3);  // indices 10, 12, 14
  {
    DatasetReader plain(tmp.path());
    EXPECT_FALSE(plain.pose_flagged(0));
  }
  const std::string header =
      "index,timestamp_ns,host_timestamp_ns,odometry,before_ns,after_ns,x,y,z,qw,qx,qy,qz,encoder_ticks\n";
  write_text(tmp.path() / "frame_poses.csv", header +
                                                 "10,1000000,5000000,matched,1,2,0,0,0,1,0,0,0,\n"
                                                 "12,2000000,10000000,unsynchronised,90,2,,,,,,,,\n");
  DatasetReader reader(tmp.path());
  EXPECT_FALSE(reader.pose_flagged(0));
  EXPECT_TRUE(reader.pose_flagged(1));
  EXPECT_TRUE(reader.pose_flagged(2));  // no row: never matched
  write_text(tmp.path() / "frame_poses.csv", header + "10,1000000,5000000,maybe,1,2,,,,,,,,\n");
  EXPECT_THAT(error_of([&] { DatasetReader r(tmp.path()); }),
              HasSubstr("frame_poses.csv:2: odometry 'maybe'"));
  write_text(tmp.path() / "frame_poses.csv", "index,odometry\n");
  EXPECT_THAT(error_of([&] { DatasetReader r(tmp.path()); }), HasSubstr("frame_poses.csv:1: header"));
}

TEST(DatasetReader, TruncatedImageIsAFormatErrorNamingTheFile) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 2);
  const auto file = tmp.path() / "frames/00000001.png";
  fs::resize_file(file, fs::file_size(file) / 2);
  DatasetReader reader(tmp.path());
  DecodeBuffer buffer;
  EXPECT_NO_THROW(reader.read(0, buffer));
  try {
    reader.read(1, buffer);
    FAIL() << "a truncated PNG decoded";
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("00000001.png"));
  }
}

TEST(DatasetReader, TruncatedPgmIsAFormatError) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Pgm, 16, 1);
  const auto file = tmp.path() / "frames/00000000.pgm";
  fs::resize_file(file, fs::file_size(file) - 100);
  DatasetReader reader(tmp.path());
  DecodeBuffer buffer;
  EXPECT_THROW(reader.read(0, buffer), FormatError);
}

TEST(DatasetReader, CorruptImageIsAFormatErrorNamingTheFile) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Tiff, 8, 1);
  write_text(tmp.path() / "frames/00000000.tiff", std::string(5000, 'x'));
  DatasetReader reader(tmp.path());
  DecodeBuffer buffer;
  EXPECT_THAT(error_of([&] { reader.read(0, buffer); }), HasSubstr("00000000.tiff"));
}

TEST(DatasetReader, CorruptImageAfterAGoodOneIsStillAnError) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 2);
  write_text(tmp.path() / "frames/00000001.png", "not an image");
  DatasetReader reader(tmp.path());
  DecodeBuffer buffer;  // the same buffer: the first frame's pixels must not pass for the second's
  reader.read(0, buffer);
  EXPECT_THAT(error_of([&] { reader.read(1, buffer); }), HasSubstr("00000001.png"));
}

TEST(DatasetReader, ImageSizeMustMatchTheSensorFile) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 1);
  save_sensor_config(default_sensor_config(80, 48), tmp.path() / "sensor.json");
  DatasetReader reader(tmp.path());
  DecodeBuffer buffer;
  EXPECT_THAT(error_of([&] { reader.read(0, buffer); }),
              ::testing::AllOf(HasSubstr("00000000.png"), HasSubstr("64 x 48"), HasSubstr("80 x 48")));
}

// The header is checked before OpenCV allocates: 60000 x 60000 at 16 bit would be 7 GB.
TEST(DatasetReader, HeaderClaimingAHugeImageIsRefusedBeforeDecoding) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 16, 1);
  const auto file = tmp.path() / "frames/00000000.png";
  std::fstream png(file, std::ios::in | std::ios::out | std::ios::binary);
  png.seekp(16);
  png.write("\x00\x00\xea\x60\x00\x00\xea\x60", 8);  // IHDR width and height 60000
  png.close();
  DatasetReader reader(tmp.path());
  DecodeBuffer buffer;
  EXPECT_THAT(error_of([&] { reader.read(0, buffer); }),
              ::testing::AllOf(HasSubstr("00000000.png"), HasSubstr("60000 x 60000")));
}

TEST(ImageFile, TiffHeaderBeyondThePixelLimitIsAFormatErrorNamingTheFile) {
  TempDir tmp;
  // Classic little-endian TIFF, one directory: ImageWidth = ImageLength = 40000 (LONG).
  std::string tiff("II*\0\x08\0\0\0\x02\0", 10);
  const auto entry = [&](char tag) {
    tiff += std::string{tag, '\x01', '\x04', '\0', '\x01', '\0', '\0', '\0', '\x40', '\x9c', '\0', '\0'};
  };
  entry('\0');
  entry('\x01');
  tiff += std::string(4, '\0');
  write_text(tmp.path() / "big.tiff", tiff);
  EXPECT_THAT(error_of([&] { (void)read_image(tmp.path() / "big.tiff"); }),
              ::testing::AllOf(HasSubstr("big.tiff"), HasSubstr("40000 x 40000")));
  write_text(tmp.path() / "frame.png", "GIF89a not one of ours");
  EXPECT_THAT(error_of([&] { (void)read_image(tmp.path() / "frame.png"); }),
              HasSubstr("not a PGM, PNG or TIFF"));
}

// PGM is read by our own decoder: given a file that only looks like Netpbm, cv::imdecode
// went on to OpenCV's other codecs (GDCM allocated 2.25 GB for the fuzzer's "P52 244").
TEST(ImageFile, PgmHeaderIsReadStrictly) {
  TempDir tmp;
  const auto error = [&](const std::string& text) {
    write_text(tmp.path() / "frame.pgm", text);
    return error_of([&] { (void)read_image(tmp.path() / "frame.pgm"); });
  };
  std::string dicom_like = "P52 244\n255\n" + std::string(4096, '\x7f');
  dicom_like.replace(128, 4, "DICM");
  EXPECT_THAT(error(dicom_like), HasSubstr("P5 is not followed by whitespace"));
  EXPECT_THAT(error("P2\n2 1\n255\n1 2\n"), HasSubstr("P2 is not a binary grey PGM (P5)"));
  EXPECT_THAT(error("P5\n2 1\n0\n\x01\x02"), HasSubstr("maxval 0 is outside 1..65535"));
  EXPECT_THAT(error("P5\n2 1\n70000\n\x01\x02"), HasSubstr("maxval 70000"));
  EXPECT_THAT(error("P5\n2 1\n255\n\x01"), HasSubstr("truncated: 1 of its 2 pixel bytes"));
  EXPECT_THAT(error("P5\n2x 1\n255\n\x01\x02"), HasSubstr("width is not followed by whitespace"));
  EXPECT_THAT(error("P5\n2 1"), HasSubstr("height is not followed by whitespace"));
  EXPECT_THAT(error("P5\n99999999999 1\n255\n"), HasSubstr("width has more than 10 digits"));
  EXPECT_THAT(error("P5\n70000 1\n255\n"), HasSubstr("70000 x 1"));
}

TEST(ImageFile, PgmWithCommentsAnd16BitSamplesDecodes) {
  TempDir tmp;
  static const char kPgm[] = "P5 # made by hand\n3\r\n# rows\n1 1000\n\x01\x02\x03\xe8\x00\x00";
  write_text(tmp.path() / "frame.pgm", std::string(kPgm, sizeof kPgm - 1));
  const Frame frame = read_image(tmp.path() / "frame.pgm");
  const FrameView& image = frame.view();
  ASSERT_EQ(image.format, PixelFormat::Mono16);
  ASSERT_EQ(image.width, 3);
  ASSERT_EQ(image.height, 1);
  EXPECT_EQ(image.at(0, 0), 0x0102);  // big-endian, as Netpbm says
  EXPECT_EQ(image.at(1, 0), 1000);
  EXPECT_EQ(image.at(2, 0), 0);
}

TEST(DatasetReader, BitDepthMustMatchTheSensorFile) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 1);
  SensorConfig twelve = small_sensor();
  twelve.camera.bit_depth = 12;
  save_sensor_config(twelve, tmp.path() / "sensor.json");
  DatasetReader reader(tmp.path());
  DecodeBuffer buffer;
  EXPECT_THAT(error_of([&] { reader.read(0, buffer); }), HasSubstr("camera.bit_depth 12"));
}

TEST(DatasetReader, PixelsBeyondTheRecordedBitDepthAreAnError) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 16, 1);
  write_text(tmp.path() / "frames.csv", "index,timestamp_ns,bit_depth\n0,0,10\n");
  DatasetReader reader(tmp.path());
  DecodeBuffer buffer;
  EXPECT_THAT(error_of([&] { reader.read(0, buffer); }), HasSubstr("10 significant bits"));
}

TEST(DatasetReader, EmptyDatasetIsAClearError) {
  TempDir tmp;
  save_sensor_config(small_sensor(), tmp.path() / "sensor.json");
  EXPECT_THAT(error_of([&] { DatasetReader r(tmp.path()); }), HasSubstr("holds no frames"));
  EXPECT_THAT(error_of([&] { DatasetReader r(tmp.path() / "missing"); }), HasSubstr("does not exist"));
}

TEST(DatasetReader, MissingSensorFileIsAClearError) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 1);
  fs::remove(tmp.path() / "sensor.json");
  EXPECT_THAT(error_of([&] { DatasetReader r(tmp.path()); }), HasSubstr("no sensor.json"));
}

TEST(DatasetWriter, RefusesFramesOfAnotherSize) {
  TempDir tmp;
  DatasetWriter writer(tmp.path(), default_sensor_config(80, 48));
  const auto px = make_pixels(0, 1, 255);
  EXPECT_THROW(writer.write_frame(view_of(px, 8), {}), ConfigError);
  EXPECT_EQ(writer.frames_written(), 0u);
}

TEST(DatasetWriter, RefusesToMixIntoAnExistingDatasetUnlessTold) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Png, 8, 2);
  EXPECT_THROW(DatasetWriter(tmp.path(), small_sensor()), IoError);
  {
    DatasetWriter writer(tmp.path(), small_sensor(), {.format = ImageFormat::Raw, .overwrite = true});
    const auto px = make_pixels(0, 1, 255);
    writer.write_frame(view_of(px, 8), {.index = 7});
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "frames"));
  DatasetReader reader(tmp.path());
  ASSERT_EQ(reader.size(), 1u);
  EXPECT_EQ(reader.info(0).index, 7u);
}

TEST(DatasetWriter, EveryRowHasItsImageWhileWriting) {
  TempDir tmp;
  DatasetWriter writer(tmp.path(), small_sensor(), {.format = ImageFormat::Png});
  const auto px = make_pixels(0, 1, 255);
  writer.write_frame(view_of(px, 8), {.index = 0});
  writer.write_frame(view_of(px, 8), {.index = 1});
  // Not closed: a reader (another process, after a crash) still sees both frames.
  DatasetReader reader(tmp.path());
  EXPECT_EQ(reader.size(), 2u);
}

TEST(RawContainer, TruncatedLastFrameIsIgnoredAndReported) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Raw, 8, 3);
  const auto file = tmp.path() / "frames.raw";
  const RawRecord last = RawFrameReader(file).records().back();
  // Cut at the last pixel, after the first one, and inside the record header.
  for (const std::uint64_t cut :
       {last.offset + last.payload_size - 1, last.offset + 1, last.header_offset + 40}) {
    fs::resize_file(file, cut);
    DatasetReader reader(tmp.path());
    EXPECT_EQ(reader.size(), 2u) << cut;
    EXPECT_GT(reader.ignored_tail(), 0u) << cut;
    DecodeBuffer buffer;
    EXPECT_EQ(reader.read(1, buffer).at(3, 2), make_pixels(1, 1, 255)[2 * kW + 3]);
  }
}

TEST(RawContainer, LastFrameWithoutItsPaddingIsWhole) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Raw, 8, 3);
  const auto file = tmp.path() / "frames.raw";
  const RawRecord last = RawFrameReader(file).records().back();
  ASSERT_LT(last.offset + last.payload_size, fs::file_size(file));
  fs::resize_file(file, last.offset + last.payload_size);
  DatasetReader reader(tmp.path());
  ASSERT_EQ(reader.size(), 3u);
  DecodeBuffer buffer;
  EXPECT_EQ(reader.read(2, buffer).at(kW - 1, kH - 1), make_pixels(2, 1, 255)[kW * kH - 1]);
}

TEST(RawContainer, GarbageInARecordHeaderEndsTheIndexThere) {
  TempDir tmp;
  write_dataset(tmp.path(), ImageFormat::Raw, 16, 3);
  const auto file = tmp.path() / "frames.raw";
  {
    RawFrameReader raw(file);
    ASSERT_EQ(raw.size(), 3u);
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(raw.records()[1].header_offset + 8));  // the index field
    f.write("\xff\xff", 2);
  }
  RawFrameReader raw(file);
  EXPECT_EQ(raw.size(), 1u);
  EXPECT_GT(raw.trailing_bytes(), 0u);
}

TEST(RawContainer, NotAContainerIsAFormatError) {
  TempDir tmp;
  write_text(tmp.path() / "x.raw", "hello");
  EXPECT_THROW(RawFrameReader(tmp.path() / "x.raw"), FormatError);
}

}  // namespace
