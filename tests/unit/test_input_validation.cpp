// SPDX-License-Identifier: BSD-3-Clause
// Library-level validation of bad values and misleading messages (issue 15): every case is a
// ConfigError naming its setting, or an error naming the file and what is wrong with it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "omniprof/calibration/settings_validation.hpp"
#include "omniprof/core/design.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/io/cloud_writer.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/dataset_writer.hpp"
#include "omniprof/io/odometry.hpp"

namespace fs = std::filesystem;
using namespace omniprof;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SettingCase {
  const char* name;
  std::function<void()> run;  ///< validates one bad setting
  const char* key;            ///< the ConfigError's key
};

class SettingsValidation : public ::testing::TestWithParam<SettingCase> {};

TEST_P(SettingsValidation, NamesTheSetting) {
  try {
    GetParam().run();
    FAIL() << GetParam().name << " was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), GetParam().key) << e.what();
    // Readable numbers: no 309-digit bound.
    EXPECT_FALSE(std::regex_search(std::string(e.what()), std::regex("[0-9]{20}"))) << e.what();
  }
}

template <class Settings>
std::function<void()> with(std::function<void(Settings&)> change) {
  return [change] {
    Settings s;
    change(s);
    validate(s);
  };
}

INSTANTIATE_TEST_SUITE_P(
    Calibration, SettingsValidation,
    ::testing::Values(
        SettingCase{"mirror threshold NaN", with<MirrorFitSettings>([](auto& s) { s.threshold = kNaN; }),
                    "threshold"},
        SettingCase{"mirror threshold -5", with<MirrorFitSettings>([](auto& s) { s.threshold = -5; }),
                    "threshold"},
        SettingCase{"mirror max residual -1",
                    with<MirrorFitSettings>([](auto& s) { s.max_rms_residual = -1; }), "max_rms_residual"},
        SettingCase{"edge roi inverted", with<EdgeSettings>([](auto& s) {
                      s.roi = {500, 500, 100, 100};
                    }),
                    "roi"},
        SettingCase{"edge roi negative", with<EdgeSettings>([](auto& s) {
                      s.roi = {-5, 0, 100, 100};
                    }),
                    "roi"},
        SettingCase{"edge threshold NaN", with<EdgeSettings>([](auto& s) { s.threshold = kNaN; }),
                    "threshold"},
        SettingCase{"edge dilation -1", with<EdgeSettings>([](auto& s) { s.dilation = -1; }), "dilation"},
        SettingCase{"loss scale NaN", with<ParamEstimationSettings>([](auto& s) { s.loss_scale = kNaN; }),
                    "loss_scale"},
        SettingCase{"min segments 0", with<ParamEstimationSettings>([](auto& s) { s.min_segments = 0; }),
                    "min_segments"},
        SettingCase{"max iterations 0", with<ParamEstimationSettings>([](auto& s) { s.max_iterations = 0; }),
                    "max_iterations"},
        SettingCase{"board direction tolerance -5",
                    with<BoardMeasurementSettings>([](auto& s) { s.direction_tolerance = -5; }),
                    "direction_tolerance"},
        SettingCase{"design max error 1e300",
                    [] {
                      DesignSpec spec;
                      spec.max_error = 1e300;
                      compute_design(spec);
                    },
                    "max-error"},
        SettingCase{"design max error NaN",
                    [] {
                      DesignSpec spec;
                      spec.max_error = kNaN;
                      compute_design(spec);
                    },
                    "max-error"}),
    [](const auto& info) {
      std::string name = info.param.name;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

TEST(SettingsValidation, DefaultsAndTheWholeImagePass) {
  EXPECT_NO_THROW(validate(MirrorFitSettings{}));
  EXPECT_NO_THROW(validate(EdgeSettings{}));  // roi all zero: the whole image
  EXPECT_NO_THROW(validate(ParamEstimationSettings{}));
  EXPECT_NO_THROW(validate(BoardMeasurementSettings{}));
  EdgeSettings s;
  s.roi = {0, 0, 1300, 1728};
  EXPECT_NO_THROW(validate(s));
}

TEST(DesignAdvice, TooLooseAnErrorSaysHowMuchToLowerIt) {
  DesignSpec spec;
  spec.max_error = 1e300;
  try {
    compute_design(spec);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("give --max-error at most"));
    EXPECT_THAT(e.what(), Not(HasSubstr("increase")));
    // The advice holds: the largest error it names gives a design.
    const std::string text = e.what();
    const auto at = text.find("at most ") + 8;
    spec.max_error = std::stod(text.substr(at)) * 1e-3 * 0.999;
    EXPECT_GT(compute_design(spec).baseline, 0);
  }
}

class FileMessages : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omniprof-validation-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dataset(int frames) {
    const fs::path path = dir_ / "ds";
    DatasetWriter writer(path, default_sensor_config(64, 48));
    std::vector<std::uint8_t> pixels(64 * 48, 10);
    for (int k = 0; k < frames; ++k) {
      FrameInfo info;
      info.index = static_cast<std::uint64_t>(k);
      info.device_timestamp_ns = 1'000'000'000 + k * 40'000'000;
      writer.write_frame({pixels.data(), 64, 48, 64, PixelFormat::Mono8, 8}, info);
    }
    writer.close();
    return path;
  }
  fs::path dir_;
};

TEST_F(FileMessages, ADirectoryIsNamedAsOne) {
  fs::create_directories(dir_ / "odometry.csv");
  EXPECT_THAT([&] { read_odometry_csv(dir_ / "odometry.csv"); },
              ::testing::ThrowsMessage<IoError>(HasSubstr("odometry.csv: is a directory, not a file")));
  EXPECT_THAT([&] { read_text_file(dir_); }, ::testing::ThrowsMessage<IoError>(HasSubstr("is a directory")));
}

TEST_F(FileMessages, IntegersBeyondInt64AreOutOfRange) {
  std::ofstream(dir_ / "odometry.csv")
      << "timestamp_ns,x,y,z,qw,qx,qy,qz\n99999999999999999999,0,0,0,1,0,0,0\n";
  EXPECT_THAT([&] { read_odometry_csv(dir_ / "odometry.csv"); },
              ::testing::ThrowsMessage<FormatError>(
                  HasSubstr("odometry.csv:2: timestamp_ns 99999999999999999999 is out of range")));
  std::ofstream(dir_ / "odometry.csv") << "timestamp_ns,x,y,z,qw,qx,qy,qz\n12a,0,0,0,1,0,0,0\n";
  EXPECT_THAT([&] { read_odometry_csv(dir_ / "odometry.csv"); },
              ::testing::ThrowsMessage<FormatError>(HasSubstr("timestamp_ns '12a' is not an integer")));
}

TEST_F(FileMessages, ADirectoryOrFifoAmongTheFramesIsNamed) {
  const fs::path ds = dataset(3);
  const fs::path second = ds / "frames" / "00000001.png";
  fs::remove(second);
  fs::create_directory(second);
  EXPECT_THAT([&] { DatasetReader{ds}; }, ::testing::ThrowsMessage<FormatError>(
                                              HasSubstr("00000001.png: is a directory, not an image file")));
  fs::remove(second);
  ASSERT_EQ(::mkfifo(second.c_str(), 0600), 0);
  EXPECT_THAT([&] { DatasetReader{ds}; },
              ::testing::ThrowsMessage<FormatError>(HasSubstr("00000001.png: is not a regular file")));
}

TEST_F(FileMessages, CloudReadersSayWhichFieldsTheFileHolds) {
  std::vector<CloudPoint> points(3);
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = {1.0f * i, 2, 3, 40, 1, 7, 0.001f, 5};
  for (const char* name : {"c.ply", "c.pcd", "c.obj"}) {
    auto writer = open_cloud_writer(dir_ / name);
    writer->write(points);
    writer->commit();
    CloudFieldSet fields;
    fields.frame = std::string(name) == "c.obj";  // overwritten by the reader
    EXPECT_EQ(read_cloud(dir_ / name, &fields).size(), 3u);
    const bool obj = std::string(name) == "c.obj";
    EXPECT_EQ(fields.frame, !obj) << name;
    EXPECT_EQ(fields.intensity, !obj) << name;
    EXPECT_EQ(fields.range_sigma, !obj) << name;
  }
}

}  // namespace
