// Point-cloud writers and readers: round trips, atomic replacement, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/cloud_writer.hpp"
#include "omniprof/core/errors.hpp"

namespace fs = std::filesystem;
using namespace omniprof;
using ::testing::HasSubstr;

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
      pts[i] = {0.001f * f - 3.25f, -0.5f * f, 12.345678f + f, 10.0f + f, static_cast<std::int32_t>(i % 2048),
                static_cast<std::uint32_t>(i / 7), 1e-5f * f};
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
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(std::memcmp(&back[i], &pts[i], sizeof(CloudPoint)), 0) << i;
  }
}

TEST_F(CloudIo, PlyHeaderIsStandard) {
  const auto path = write("h.ply", sample(3));
  const std::string text = read_text_file(path);
  EXPECT_EQ(text.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("\nelement vertex 3\n"));
  EXPECT_THAT(text, HasSubstr("property float x\nproperty float y\nproperty float z\n"));
  EXPECT_THAT(text, HasSubstr("property float range_sigma\nend_header\n"));
  EXPECT_EQ(text.size() - (text.find("end_header\n") + 11), 3 * sizeof(CloudPoint));
}

TEST_F(CloudIo, EmptyCloudsAreValidFiles) {
  EXPECT_TRUE(read_ply(write("e.ply", {})).empty());
  EXPECT_TRUE(read_pcd(write("e.pcd", {})).empty());
  EXPECT_TRUE(read_obj(write("e.obj", {})).empty());
}

TEST_F(CloudIo, PcdRoundTripKeepsXyzAndIntensity) {
  const auto pts = sample(40000);
  const auto back = read_pcd(write("a.pcd", pts));
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(back[i].x, pts[i].x);
    ASSERT_EQ(back[i].z, pts[i].z);
    ASSERT_EQ(back[i].intensity, pts[i].intensity);
  }
  EXPECT_THAT(read_text_file(dir_ / "a.pcd"), HasSubstr("\nPOINTS 40000\nDATA binary\n"));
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
  for (const char* name : {"keep.ply", "new.obj", "new.pcd"}) {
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

}  // namespace
