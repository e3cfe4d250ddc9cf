// SPDX-License-Identifier: BSD-3-Clause
// odometry.csv: round trip and every kind of bad row.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/odometry.hpp"

namespace fs = std::filesystem;
using namespace omniprof;
using ::testing::HasSubstr;

namespace {

class OdometryCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = fs::temp_directory_path() / ("omniprof-odometry-" + std::to_string(::getpid()) + ".csv");
  }
  void TearDown() override { fs::remove(path_); }
  void write(const std::string& text) { std::ofstream(path_, std::ios::binary) << text; }
  std::string error() {
    try {
      read_odometry_csv(path_);
    } catch (const FormatError& e) {
      return e.what();
    }
    return "no FormatError";
  }
  fs::path path_;
};

constexpr const char* kHeader = "timestamp_ns,x,y,z,qw,qx,qy,qz\n";

TEST_F(OdometryCsv, RoundTripKeepsEveryBit) {
  std::vector<PoseSample> samples(3);
  for (int i = 0; i < 3; ++i) {
    samples[i].timestamp_ns = 1'000'000'007LL * i;
    samples[i].position = {0.1 * i, -2.0 / 3.0 * i, 1e-9 * i};
    samples[i].rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 2, 3).normalized()));
  }
  write_odometry_csv(path_, samples);
  const auto back = read_odometry_csv(path_);
  ASSERT_EQ(back.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].timestamp_ns, samples[i].timestamp_ns);
    EXPECT_EQ(back[i].position, samples[i].position);
    EXPECT_NEAR(back[i].rotation.angularDistance(samples[i].rotation), 0.0, 1e-15);
  }
}

TEST_F(OdometryCsv, MalformedRowNamesFileAndLine) {
  write(std::string(kHeader) + "0,0,0,0,1,0,0,0\n10,0,0,0,1,0,0\n");
  EXPECT_THAT(error(), HasSubstr(path_.string() + ":3: expected 8 fields"));
  write(std::string(kHeader) + "0,0,0,0,1,0,0,0\n\n10,abc,0,0,1,0,0,0\n");
  EXPECT_THAT(error(), HasSubstr(":4: x 'abc' is not a number"));
}

TEST_F(OdometryCsv, WrongHeaderIsAnError) {
  write("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n");
  EXPECT_THAT(error(), HasSubstr(":1: header"));
}

TEST_F(OdometryCsv, NonIncreasingTimestampsAreAnError) {
  write(std::string(kHeader) + "0,0,0,0,1,0,0,0\n10,0,0,0,1,0,0,0\n10,0,0,0,1,0,0,0\n");
  EXPECT_THAT(error(), HasSubstr(":4: timestamp 10 does not increase"));
}

TEST_F(OdometryCsv, NanIsAnError) {
  write(std::string(kHeader) + "0,0,nan,0,1,0,0,0\n");
  EXPECT_THAT(error(), HasSubstr(":2: y is not finite"));
}

TEST_F(OdometryCsv, NonUnitQuaternionIsAnError) {
  write(std::string(kHeader) + "0,0,0,0,1,0.1,0,0\n");
  EXPECT_THAT(error(), HasSubstr(":2: quaternion"));
}

TEST_F(OdometryCsv, WriterRefusesNonIncreasingTimes) {
  std::vector<PoseSample> samples(2);
  EXPECT_THROW(write_odometry_csv(path_, samples), DomainError);
  EXPECT_FALSE(fs::exists(path_));
}

// Hardening: a header-only file is an error, not "no odometry" (identity poses applied);
// a position beyond any survey is refused rather than written as inf points.
TEST_F(OdometryCsv, HeaderOnlyAndAbsurdPositionsAreErrors) {
  write("timestamp_ns,x,y,z,qw,qx,qy,qz\n");
  EXPECT_NE(error().find("holds the header but no samples"), std::string::npos) << error();
  write("timestamp_ns,x,y,z,qw,qx,qy,qz\n0,1e300,0,0,1,0,0,0\n");
  EXPECT_NE(error().find("x = 1e+300 m is beyond any survey"), std::string::npos) << error();
  write("timestamp_ns,x,y,z,qw,qx,qy,qz\n0,0,0,-2e7,1,0,0,0\n");
  EXPECT_NE(error().find("z = -2e+07 m"), std::string::npos) << error();
  EXPECT_THROW(write_odometry_csv(path_, std::vector<PoseSample>{}), DomainError);
}

}  // namespace
