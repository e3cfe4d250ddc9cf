// SPDX-License-Identifier: BSD-3-Clause
// Point-cloud writers and readers: round trips, atomic replacement, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/cloud_writer.hpp"

namespace fs = std::filesystem;
using namespace omniprof;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

namespace {

class CloudIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omniprof-cloud-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::vector<CloudPoint> sample(std::size_t n) {
    std::vector<CloudPoint> pts(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float f = static_cast<float>(i);
      pts[i] = {0.001f * f - 3.25f,
                -0.5f * f,
                12.345678f + f,
                10.0f + f,
                static_cast<std::int32_t>(i % 2048),
                static_cast<std::uint32_t>(i / 7),
                1e-5f * f,
                static_cast<std::int64_t>(i / 7) * 40000000 + 1};
    }
    return pts;
  }
  // Written in uneven batches, as the pipeline does.
  fs::path write(const std::string& name, const std::vector<CloudPoint>& pts) {
    const fs::path path = dir_ / name;
    auto writer = open_cloud_writer(path);
    for (std::size_t start = 0; start < pts.size(); start += 997) {
      writer->write(std::span(pts).subspan(start, std::min<std::size_t>(997, pts.size() - start)));
    }
    EXPECT_EQ(writer->points(), pts.size());
    writer->commit();
    return path;
  }
  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(CloudIo, PlyRoundTripKeepsEveryField) {
  const auto pts = sample(5000);
  const auto back = read_ply(write("a.ply", pts));
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(back[i], pts[i]) << i;
}

TEST_F(CloudIo, PlyHeaderIsStandard) {
  const auto path = write("h.ply", sample(3));
  const std::string text = read_text_file(path);
  EXPECT_EQ(text.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("\nelement vertex 3\n"));
  EXPECT_THAT(text, HasSubstr("property float x\nproperty float y\nproperty float z\n"));
  // Signed ints only: Open3D 0.16 skips "uint" properties.
  EXPECT_THAT(text, HasSubstr("property float intensity\nproperty int ray\nproperty int frame\n"
                              "property float range_sigma\nproperty double time\nend_header\n"));
  EXPECT_EQ(text.size() - (text.find("end_header\n") + 11), 3 * 36u);
}

TEST_F(CloudIo, EmptyCloudsAreValidFiles) {
  EXPECT_TRUE(read_ply(write("e.ply", {})).empty());
  EXPECT_TRUE(read_pcd(write("e.pcd", {})).empty());
  EXPECT_TRUE(read_obj(write("e.obj", {})).empty());
}

TEST_F(CloudIo, PcdRoundTripKeepsEveryField) {
  const auto pts = sample(40000);
  const auto back = read_pcd(write("a.pcd", pts));
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(back[i], pts[i]) << i;
  const std::string text = read_text_file(dir_ / "a.pcd");
  EXPECT_THAT(text, HasSubstr("\nFIELDS x y z intensity ray frame range_sigma time\nSIZE 4 4 4 4 4 4 4 8\n"
                              "TYPE F F F F I I F F\n"));
  EXPECT_THAT(text, HasSubstr("\nPOINTS 40000\nDATA binary\n"));
}

TEST_F(CloudIo, ObjRoundTripToTheMicrometre) {
  auto pts = sample(3000);
  pts[5].x = -0.0000004f;  // rounds to -0.000000: the sign must not garble the number
  const auto back = read_obj(write("a.obj", pts));
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_NEAR(back[i].x, pts[i].x, 1e-6 + 2e-7 * std::abs(pts[i].x)) << i;
    ASSERT_NEAR(back[i].y, pts[i].y, 1e-6 + 2e-7 * std::abs(pts[i].y)) << i;
    ASSERT_NEAR(back[i].z, pts[i].z, 1e-6 + 2e-7 * std::abs(pts[i].z)) << i;
  }
  const std::string text = read_text_file(dir_ / "a.obj");
  EXPECT_THAT(text, HasSubstr("\nv -3.250000 0.000000 12.345678\n"));
}

TEST_F(CloudIo, MalformedObjVertexNamesFileAndLine) {
  std::ofstream(dir_ / "bad.obj") << "# c\nv 1 2 3\nv 1 x 3\n";
  try {
    read_obj(dir_ / "bad.obj");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.obj:3:"));
  }
}

TEST_F(CloudIo, TruncatedPlyIsAFormatError) {
  const auto path = write("t.ply", sample(100));
  fs::resize_file(path, fs::file_size(path) - 10);
  EXPECT_THROW(read_ply(path), FormatError);
}

TEST_F(CloudIo, UncommittedWriterLeavesNothingAndKeepsTheOldFile) {
  std::ofstream(dir_ / "keep.ply") << "old";
  for (const char* name : {"keep.ply", "new.obj", "new.pcd", "new.las"}) {
    auto writer = open_cloud_writer(dir_ / name);
    writer->write(sample(10));
  }  // destroyed without commit, as when processing fails
  EXPECT_EQ(read_text_file(dir_ / "keep.ply"), "old");
  EXPECT_FALSE(fs::exists(dir_ / "new.obj"));
  EXPECT_FALSE(fs::exists(dir_ / "new.pcd"));
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary file left either
}

TEST_F(CloudIo, UnknownExtensionIsAConfigError) {
  try {
    open_cloud_writer(dir_ / "cloud.xyz");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "output");
    EXPECT_THAT(e.what(), HasSubstr(".xyz"));
  }
  EXPECT_EQ(files_in_dir(), 0u);
  EXPECT_EQ(cloud_format_for("A.PLY"), CloudFormat::Ply);
}

TEST_F(CloudIo, UnwritableFolderIsAnIoError) {
  EXPECT_THROW(open_cloud_writer(dir_ / "missing" / "c.ply"), IoError);
}

// Readers take what other tools write: ASCII, big-endian, extra elements and fields.
TEST_F(CloudIo, PlyReaderTakesAsciiAndOtherFieldSets) {
  std::ofstream(dir_ / "a.ply") << "ply\r\nformat ascii 1.0\r\ncomment PCL style\r\nelement vertex 2\r\n"
                                   "property double x\r\nproperty double y\r\nproperty double z\r\n"
                                   "property uchar red\r\nproperty uint frame\r\nproperty double time\r\n"
                                   "element camera 1\r\nproperty float view_px\r\nend_header\r\n"
                                   "1 2 3 255 7 0.5\r\n-1 -2 -3.5 0 4294967295 1e-9\r\n0\r\n";
  const auto pts = read_ply(dir_ / "a.ply");
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0], (CloudPoint{1, 2, 3, 0, 0, 7, 0, 500000000}));
  EXPECT_EQ(pts[1].z, -3.5f);
  EXPECT_EQ(pts[1].frame, 4294967295u);
  EXPECT_EQ(pts[1].time_ns, 1);
}

TEST_F(CloudIo, PlyReaderTakesBigEndianAfterAnotherElement) {
  std::string data =
      "ply\nformat binary_big_endian 1.0\nelement face 1\nproperty short f\n"
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  data += std::string("\x00\x01", 2);                                           // the face
  data += std::string("\x3f\x80\x00\x00\x40\x00\x00\x00\xc0\x40\x00\x00", 12);  // 1, 2, -3
  std::ofstream(dir_ / "b.ply", std::ios::binary) << data;
  const auto pts = read_ply(dir_ / "b.ply");
  ASSERT_EQ(pts.size(), 1u);
  EXPECT_EQ(pts[0], (CloudPoint{1, 2, -3}));
}

TEST_F(CloudIo, PcdReaderTakesAsciiWithPaddingAndNan) {
  std::ofstream(dir_ / "a.pcd") << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z _ rgb frame\nSIZE 8 8 8 1 4 2\n"
                                   "TYPE F F F U F U\nCOUNT 1 1 1 3 1 1\nWIDTH 3\nHEIGHT 1\n"
                                   "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                                   "1 2 3 0 0 0 4.2e-39 9\nnan nan nan 0 0 0 0 0\n-1 0.25 5 0 0 0 0 65535\n";
  const auto pts = read_pcd(dir_ / "a.pcd");
  ASSERT_EQ(pts.size(), 2u);  // the NaN point (no peak) is left out
  EXPECT_EQ(pts[0], (CloudPoint{1, 2, 3, 0, 0, 9}));
  EXPECT_EQ(pts[1], (CloudPoint{-1, 0.25f, 5, 0, 0, 65535}));
}

TEST_F(CloudIo, OrganisedPcdHasARowAFrame) {
  auto writer = open_cloud_writer(dir_ / "o.pcd", {.organized = true, .rays = 4});
  for (std::uint32_t f = 0; f < 3; ++f) {
    writer->begin_frame({.index = f, .timestamp_ns = f * 10});
    const CloudPoint p{1.0f * f, 0, 0, 0, static_cast<std::int32_t>(f), f, 0, f * 10};
    writer->write(std::span(&p, 1));
  }
  writer->commit();
  const std::string text = read_text_file(dir_ / "o.pcd");
  EXPECT_THAT(text, HasSubstr("\nWIDTH 4\nHEIGHT 3\n"));
  EXPECT_THAT(text, HasSubstr("\nPOINTS 12\n"));
  const auto back = read_pcd(dir_ / "o.pcd");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2], (CloudPoint{2, 0, 0, 0, 2, 2, 0, 20}));
  auto bad = open_cloud_writer(dir_ / "p.pcd", {.organized = true, .rays = 4});
  const CloudPoint p{};
  EXPECT_THROW(bad->write(std::span(&p, 1)), Error);  // outside a frame
}

// Each reader names the file and the problem; none crashes on a damaged file.
TEST_F(CloudIo, DamagedFilesAreFormatErrors) {
  const std::pair<const char*, const char*> cases[] = {
      {"nomagic.ply", "plx\nend_header\n"},
      {"noend.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"},
      {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n"},
      {"badtype.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n"},
      {"list.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar int i\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n"},
      {"shortascii.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n1 2 3\n"},
      {"nan.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n1 two 3\n"},
      {"nodata.pcd", "VERSION 0.7\nFIELDS x y z\n"},
      {"badkey.pcd", "VERSION 0.7\nFELDS x y z\nDATA ascii\n"},
      {"lengths.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n"},
      {"type.pcd", "FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n"},
      {"points.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"},
      {"short.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nDATA binary\n0123456789ab"},
      {"compressed.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA binary_compressed\n"},
      {"word.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 x 3\n"},
  };
  for (const auto& [name, text] : cases) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    try {
      read_cloud(dir_ / name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_THAT(e.what(), HasSubstr(name));
    }
  }
}

TEST_F(CloudIo, TruncatedPcdIsAFormatError) {
  const auto path = write("t.pcd", sample(100));
  fs::resize_file(path, fs::file_size(path) - 1);
  EXPECT_THROW(read_pcd(path), FormatError);
}

TEST_F(CloudIo, LasAndMcapAreWrittenNotRead) {
  write("w.las", sample(10));
  EXPECT_THROW(read_cloud(dir_ / "w.las"), FormatError);
}

TEST_F(CloudIo, LasRefusesPointsBeyondItsRange) {
  auto pts = sample(3);
  pts[2].x = 3e5f;  // 300 km from the first point: more than int32 steps of 0.1 mm
  auto writer = open_cloud_writer(dir_ / "far.las");
  EXPECT_THROW(writer->write(pts), Error);
  writer.reset();
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(CloudIo, McapNeedsFrames) {
  auto writer = open_cloud_writer(dir_ / "m.mcap");
  const auto pts = sample(2);
  EXPECT_THROW(writer->write(pts), Error);
}

TEST_F(CloudIo, ColorNamesAreChecked) {
  EXPECT_EQ(parse_cloud_color("range_sigma"), CloudColor::RangeSigma);
  EXPECT_THROW(parse_cloud_color("rainbow"), ConfigError);
}

TEST_F(CloudIo, IndexFieldsThatAreNoIndexAreFormatErrors) {
  const std::pair<const char*, const char*> cases[] = {
      {"ray.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
       "property float ray\nend_header\n1 2 3 1.5\n"},
      {"frame.pcd",
       "FIELDS x y z frame\nSIZE 4 4 4 8\nTYPE F F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3 -1\n"},
  };
  for (const auto& [name, text] : cases) {
    std::ofstream(dir_ / name) << text;
    EXPECT_THAT([&] { read_cloud(dir_ / name); },
                ThrowsMessage<FormatError>(HasSubstr("is not a valid index")))
        << name;
  }
}

TEST_F(CloudIo, LasCarriesTheCrsAsWkt) {
  auto writer = open_cloud_writer(dir_ / "crs.las", {.crs = "EPSG:25832"});
  writer->write(sample(3));
  writer->commit();
  const std::string bytes = read_text_file(dir_ / "crs.las");
  std::uint32_t vlrs = 0, offset = 0;
  std::memcpy(&offset, bytes.data() + 96, 4);
  std::memcpy(&vlrs, bytes.data() + 100, 4);
  EXPECT_EQ(vlrs, 2u);
  const auto record = bytes.find("LASF_Projection");
  ASSERT_NE(record, std::string::npos);
  std::uint16_t id = 0;
  std::memcpy(&id, bytes.data() + record + 16, 2);
  EXPECT_EQ(id, 2112);
  EXPECT_THAT(bytes.substr(record, offset - record), HasSubstr("ETRS89 / UTM zone 32N"));
  EXPECT_EQ(bytes.size(), offset + 3 * 42u);  // the points follow the WKT
}

TEST_F(CloudIo, UnknownCrsIsAConfigErrorAndLeavesNothing) {
  EXPECT_THAT([&] { open_cloud_writer(dir_ / "bad.las", {.crs = "EPSG:999999"}); },
              ThrowsMessage<ConfigError>(HasSubstr("EPSG:999999")));
  EXPECT_EQ(files_in_dir(), 0u);
}

TEST_F(CloudIo, McapIsFramedByItsMagicAndIndexed) {
  auto writer = open_cloud_writer(dir_ / "m.mcap");
  writer->begin_frame({.index = 0, .timestamp_ns = 5});
  writer->write(sample(4));
  writer->commit();
  const std::string bytes = read_text_file(dir_ / "m.mcap");
  const std::string magic("\x89MCAP0\r\n", 8);
  EXPECT_EQ(bytes.substr(0, 8), magic);
  EXPECT_EQ(bytes.substr(bytes.size() - 8), magic);
  // Footer: opcode 0x02, length 20, summary start (non-zero: there is a summary).
  const std::size_t footer = bytes.size() - 8 - 29;
  EXPECT_EQ(bytes[footer], '\x02');
  std::uint64_t summary = 0;
  std::memcpy(&summary, bytes.data() + footer + 9, 8);
  EXPECT_GT(summary, 8u);
  EXPECT_LT(summary, footer);
  EXPECT_NE(bytes.find("sensor_msgs/msg/PointCloud2"), std::string::npos);
  EXPECT_NE(bytes.find("/omniprof/profile"), std::string::npos);
}

}  // namespace
