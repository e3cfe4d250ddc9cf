// SPDX-License-Identifier: BSD-3-Clause
// Hostile files (issue 15, "crashes, unbounded memory, hangs" and "wrong results"): one
// table row a case; each must be a clear error naming the file and the problem, found
// before anything is allocated from the claimed sizes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "omniprof/core/design_sweep.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/odometry.hpp"
#include "omniprof/io/raw_frames.hpp"

namespace fs = std::filesystem;
using namespace omniprof;
using ::testing::HasSubstr;

namespace {

class BadFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omniprof-bad-files-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

// The message of the FormatError or IoError `read` throws; "" when it throws none.
template <typename Read>
std::string error_of(Read&& read) {
  try {
    read();
  } catch (const FormatError& e) {
    return e.what();
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

struct CountCase {
  const char* name;    // file name: the extension picks the reader
  std::string header;  // the whole file
  const char* error;   // what the message must say
};

std::string ply(const std::string& encoding, const std::string& count) {
  return "ply\nformat " + encoding + " 1.0\nelement vertex " + count +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

std::string pcd(const std::string& width, const std::string& height, const std::string& data) {
  return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + width + "\nHEIGHT " +
         height + "\nDATA " + data + "\n";
}

TEST_F(BadFiles, CloudHeaderCountsAreCheckedAgainstTheFileBeforeUse) {
  const std::vector<CountCase> cases = {
      {"abc.ply", ply("ascii", "abc"), "element vertex 'abc' is not a count"},
      {"minus.ply", ply("ascii", "-5"), "element vertex '-5' is not a count"},
      {"minus_bin.ply", ply("binary_little_endian", "-5"), "element vertex '-5' is not a count"},
      {"huge.ply", ply("ascii", "658812288346769701"), "element vertex 658812288346769701 is more than"},
      {"huge_bin.ply", ply("binary_little_endian", "658812288346769701"),
       "element vertex 658812288346769701 is more than"},
      {"beyond64.ply", ply("binary_little_endian", "99999999999999999999"), "is not a count"},
      {"minus.pcd", pcd("-5", "1", "ascii"), "WIDTH '-5' is not a count"},
      {"huge.pcd", pcd("658812288346769701", "1", "binary"), "WIDTH 658812288346769701 is more than"},
      {"product.pcd", pcd("50", "50", "binary"), "WIDTH x HEIGHT = 50 x 50 is more than"},
  };
  for (const CountCase& c : cases) {
    const fs::path file = write(c.name, c.header);
    const std::string message = error_of([&] { read_cloud(file); });
    EXPECT_THAT(message, HasSubstr(c.error)) << c.name;
    EXPECT_THAT(message, HasSubstr(c.name)) << "the error does not name the file";
  }
}

TEST_F(BadFiles, DevicesAndFoldersAreRefusedNotReadForever) {
  for (const char* name : {"zero.ply", "zero.pcd", "zero.obj"}) {
    fs::create_symlink("/dev/zero", dir_ / name);
    EXPECT_THAT(error_of([&] { read_cloud(dir_ / name); }), HasSubstr("not a regular file")) << name;
  }
  fs::create_symlink("/dev/zero", dir_ / "odometry.csv");
  EXPECT_THAT(error_of([&] { read_odometry_csv(dir_ / "odometry.csv"); }), HasSubstr("not a regular file"));
  fs::create_directory(dir_ / "folder.ply");
  EXPECT_THAT(error_of([&] { read_cloud(dir_ / "folder.ply"); }), HasSubstr("is a directory"));
}

TEST_F(BadFiles, HeaderLinesHaveAMaximumLength) {
  const std::string endless(10000, 'a');
  EXPECT_THAT(error_of([&] { read_cloud(write("long.ply", "ply\n" + endless)); }),
              HasSubstr("header line 2 is longer than 4096 bytes"));
  EXPECT_THAT(error_of([&] { read_cloud(write("long.pcd", "VERSION 0.7\n" + endless)); }),
              HasSubstr("header line 2: longer than 4096 bytes"));
}

// Already refused on main; kept here so that the cases of the issue stay together.
TEST_F(BadFiles, OdometryWithoutSamplesOrWithAbsurdPositionsIsAnError) {
  const std::string header = "timestamp_ns,x,y,z,qw,qx,qy,qz\n";
  EXPECT_THAT(error_of([&] { read_odometry_csv(write("a.csv", header)); }),
              HasSubstr("holds the header but no samples"));
  EXPECT_THAT(error_of([&] { read_odometry_csv(write("b.csv", header + "1,1e300,0,0,1,0,0,0\n")); }),
              HasSubstr("x = 1e+300 m is beyond any survey"));
}

// FNV-1a, as frames.raw checksums its record headers: the crafted records below are
// damaged only in what they claim, not in their checksum.
std::uint32_t fnv1a(const unsigned char* p, std::size_t n) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 16777619u;
  return h;
}

TEST_F(BadFiles, RawRecordsClaimingHugeFramesEndTheIndexBeforeAnyAllocation) {
  struct Claim {
    std::uint32_t width, height;
  };
  for (const Claim c : {Claim{100000, 100000}, Claim{1u << 31, 1}, Claim{65536, 65536}}) {
    const fs::path file = dir_ / "frames.raw";
    {
      RawFrameWriter writer(file);
      std::vector<std::uint8_t> pixels(64 * 48);
      writer.write({pixels.data(), 64, 48, 64, PixelFormat::Mono8, 8}, {});
      writer.close();
    }
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    unsigned char header[64];
    f.seekg(4096).read(reinterpret_cast<char*>(header), sizeof header);  // the first record
    const std::uint64_t payload = std::uint64_t{c.width} * c.height;
    std::memcpy(header + 32, &c.width, 4);
    std::memcpy(header + 36, &c.height, 4);
    std::memcpy(header + 40, &payload, 8);
    const std::uint32_t checksum = fnv1a(header, 60);
    std::memcpy(header + 60, &checksum, 4);
    f.seekp(4096).write(reinterpret_cast<const char*>(header), sizeof header);
    f.close();
    const RawFrameReader reader(file);
    EXPECT_EQ(reader.size(), 0u) << c.width << " x " << c.height << " was indexed";
    EXPECT_GT(reader.trailing_bytes(), 0u) << "not reported as a damaged tail";
  }
}

TEST(BadSweeps, GridsAreBoundedBeforeAllocation) {
  struct Case {
    int curvature, baseline;
    const char* error;
  };
  for (const Case& c : {Case{1'000'000'000, 10, "curvature_steps: 1000000000 steps is more than"},
                        Case{10, 1'000'000'000, "baseline_steps: 1000000000 steps is more than"},
                        Case{10'000, 10'000, "a 10000 x 10000 grid is more than the 16000000 nodes"}}) {
    SweepOptions o;
    o.curvature_steps = c.curvature;
    o.baseline_steps = c.baseline;
    try {
      sweep_design(DesignSpec{}, o);
      ADD_FAILURE() << c.error << ": accepted";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.error));
    }
  }
}

TEST(BadSweeps, TheInterruptCheckEndsASweep) {
  SweepOptions o;
  int rows = 0;
  o.check_interrupt = [&rows] {
    if (++rows == 3) throw Interrupted("stop");
  };
  EXPECT_THROW(sweep_design(DesignSpec{}, o), Interrupted);
  EXPECT_EQ(rows, 3);
}

}  // namespace
