// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/io/sensor_file.hpp"

using namespace omniprof;
using nlohmann::json;

namespace {

json contract_example() {
  return json::parse(R"({
    "format": "omniprof-sensor/1",
    "camera":  {"width": 2320, "height": 1728, "pixel_size": 7e-6},
    "lens":    {"magnification": 0.75},
    "mirror":  {"focal_length": 0.005166, "center": [1159.5, 863.5]},
    "laser":   {"baseline": 0.70212, "fan": [-45.0, 225.0]},
    "extraction": {"rays": 2048, "threshold": 20, "r_min": 60, "r_max": 864},
    "mount":   {"translation": [0.0, 0.0, 0.0], "rotation": [1.0, 0.0, 0.0, 0.0]}
  })");
}

// Expects a ConfigError whose key() is `key`.
void expect_key_error(const json& doc, const std::string& key) {
  try {
    parse_sensor_config(doc.dump(), "sensor.json");
    FAIL() << "expected an error for " << key;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sensor.json"), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(SensorConfig, ParsesContractExample) {
  const auto c = parse_sensor_config(contract_example().dump(), "x.json");
  EXPECT_EQ(c.camera.width, 2320);
  EXPECT_EQ(c.camera.height, 1728);
  EXPECT_DOUBLE_EQ(c.camera.pixel_size, 7e-6);
  EXPECT_DOUBLE_EQ(c.magnification, 0.75);
  EXPECT_DOUBLE_EQ(c.focal_length, 0.005166);
  EXPECT_DOUBLE_EQ(c.center.x(), 1159.5);
  EXPECT_DOUBLE_EQ(c.baseline, 0.70212);
  EXPECT_EQ(c.extraction.rays, 2048);
  EXPECT_DOUBLE_EQ(c.extraction.r_max, 864);
  EXPECT_TRUE(c.mount.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(SensorConfig, OptionalKeysTakeContractDefaults) {
  auto doc = contract_example();
  doc.erase("extraction");
  doc.erase("mount");
  doc["laser"].erase("fan");
  doc.erase("format");
  const auto c = parse_sensor_config(doc.dump(), "x.json");
  EXPECT_EQ(c.extraction.rays, 2048);
  EXPECT_DOUBLE_EQ(c.extraction.threshold, 20);
  EXPECT_DOUBLE_EQ(c.extraction.r_min, 60);
  EXPECT_DOUBLE_EQ(c.extraction.r_max, 864);  // height / 2
  EXPECT_DOUBLE_EQ(c.fan_start_deg, -45);
  EXPECT_DOUBLE_EQ(c.fan_end_deg, 225);
}

TEST(SensorConfig, CurvatureInsteadOfFocalLength) {
  auto doc = contract_example();
  doc["mirror"].erase("focal_length");
  doc["mirror"]["curvature"] = 48.22;
  const auto c = parse_sensor_config(doc.dump(), "x.json");
  EXPECT_NEAR(c.curvature(), 48.22, 1e-12);
}

TEST(SensorConfig, YamlIsAccepted) {
  const std::string yaml = R"(camera: {width: 640, height: 480, pixel_size: 7.0e-6}
lens: {magnification: 0.75}
mirror: {curvature: 48.22, center: [319.5, 239.5]}
laser: {baseline: 0.7569}
extraction: {r_min: 10}
)";
  const auto c = parse_sensor_config(yaml, "sensor.yaml");
  EXPECT_EQ(c.camera.width, 640);
  EXPECT_DOUBLE_EQ(c.extraction.r_max, 240);
  EXPECT_DOUBLE_EQ(c.extraction.r_min, 10);
}

TEST(SensorConfig, RoundTripThroughJson) {
  auto c = parse_sensor_config(contract_example().dump(), "x.json");
  c.mount.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  c.mount.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const auto back = parse_sensor_config(to_json(c), "y.json");
  EXPECT_DOUBLE_EQ(back.focal_length, c.focal_length);
  EXPECT_DOUBLE_EQ(back.baseline, c.baseline);
  EXPECT_TRUE(back.mount.isApprox(c.mount, 1e-12));
}

TEST(SensorConfig, SaveAndLoadFile) {
  const auto dir = std::filesystem::temp_directory_path() / "omniprof_test_sensor_config";
  std::filesystem::create_directories(dir);
  const auto c = default_sensor_config(640, 480);
  save_sensor_config(c, dir / "sensor.json");
  const auto back = load_sensor_config(dir / "sensor.json");
  EXPECT_EQ(back.camera.width, 640);
  EXPECT_NEAR(back.curvature(), 48.22, 1e-9);
  EXPECT_THROW(load_sensor_config(dir / "missing.json"), IoError);
  std::filesystem::remove_all(dir);
}

TEST(SensorConfig, MissingKeysAreNamed) {
  for (const auto& [section, key] :
       std::vector<std::pair<std::string, std::string>>{{"camera", "width"},
                                                        {"camera", "height"},
                                                        {"camera", "pixel_size"},
                                                        {"lens", "magnification"},
                                                        {"mirror", "center"},
                                                        {"laser", "baseline"}}) {
    auto doc = contract_example();
    doc[section].erase(key);
    expect_key_error(doc, section + "." + key);
  }
}

TEST(SensorConfig, BothOrNeitherFocalLengthAndCurvature) {
  auto both = contract_example();
  both["mirror"]["curvature"] = 48.0;
  expect_key_error(both, "mirror.focal_length");
  auto neither = contract_example();
  neither["mirror"].erase("focal_length");
  expect_key_error(neither, "mirror.focal_length");
}

TEST(SensorConfig, WrongTypesAreNamed) {
  auto doc = contract_example();
  doc["camera"]["width"] = "2320";
  expect_key_error(doc, "camera.width");
  doc = contract_example();
  doc["camera"]["width"] = 2320.5;
  expect_key_error(doc, "camera.width");
  doc = contract_example();
  doc["mirror"]["center"] = {1.0};
  expect_key_error(doc, "mirror.center");
  doc = contract_example();
  doc["lens"] = 0.75;
  expect_key_error(doc, "lens.magnification");
}

TEST(SensorConfig, NonFiniteValuesAreRejected) {
  // JSON has no NaN literal; YAML does.
  const std::string yaml = R"(camera: {width: 640, height: 480, pixel_size: .nan}
lens: {magnification: 0.75}
mirror: {curvature: 48.22, center: [319.5, 239.5]}
laser: {baseline: 0.7569}
extraction: {r_min: 10}
)";
  try {
    parse_sensor_config(yaml, "sensor.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "camera.pixel_size");
  }
}

TEST(SensorConfig, OutOfRangeValuesAreNamed) {
  const std::vector<std::tuple<std::string, std::string, json>> cases = {
      {"camera", "pixel_size", -7e-6}, {"camera", "width", 0},          {"lens", "magnification", 0},
      {"mirror", "focal_length", 0.0}, {"mirror", "focal_length", -1},  {"laser", "baseline", -0.5},
      {"extraction", "r_min", -1},     {"extraction", "r_max", 60},     {"extraction", "r_max", 10},
      {"extraction", "rays", 0},       {"extraction", "threshold", -3},
  };
  for (const auto& [section, key, value] : cases) {
    auto doc = contract_example();
    doc[section][key] = value;
    expect_key_error(doc, section + "." + key);
  }
  auto doc = contract_example();
  doc["mirror"]["center"] = {2400.0, 800.0};
  expect_key_error(doc, "mirror.center");
  doc["mirror"]["center"] = {1000.0, -3.0};
  expect_key_error(doc, "mirror.center");
  doc = contract_example();
  doc["laser"]["fan"] = {-90.0, 300.0};
  expect_key_error(doc, "laser.fan");
  doc["laser"]["fan"] = {100.0, 50.0};
  expect_key_error(doc, "laser.fan");
  doc = contract_example();
  doc["mount"]["rotation"] = {1.0, 1.0, 0.0, 0.0};
  expect_key_error(doc, "mount.rotation");
}

TEST(SensorConfig, RmaxPastImageEdgeIsLegal) {
  auto doc = contract_example();
  doc["extraction"]["r_max"] = 5000;
  EXPECT_NO_THROW(parse_sensor_config(doc.dump(), "x.json"));
}

TEST(SensorConfig, ZeroWidthFanIsLegal) {
  auto doc = contract_example();
  doc["laser"]["fan"] = {10.0, 10.0};
  EXPECT_NO_THROW(parse_sensor_config(doc.dump(), "x.json"));
}

TEST(SensorConfig, GarbageIsAFormatError) {
  EXPECT_THROW(parse_sensor_config("{\"camera\": ", "x.json"), FormatError);
  EXPECT_THROW(parse_sensor_config("[1, 2]", "x.json"), FormatError);
  EXPECT_THROW(parse_sensor_config("{\"format\": \"other/2\"}", "x.json"), ConfigError);
}

TEST(SensorConfig, UnknownKeysInsideSectionsAreErrorsWithASuggestion) {
  auto doc = contract_example();
  doc["extraction"].erase("threshold");
  doc["extraction"]["treshold"] = 5;
  expect_key_error(doc, "extraction.treshold");
  try {
    parse_sensor_config(doc.dump(), "sensor.json");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'extraction.threshold'?"), std::string::npos)
        << e.what();
  }
  for (const std::string section : {"camera", "lens", "mirror", "laser", "mount"}) {
    doc = contract_example();
    doc[section]["colour"] = 1;
    expect_key_error(doc, section + ".colour");
  }
}

TEST(SensorConfig, TopLevelNearMissesAreErrorsOtherKeysAreIgnored) {
  for (const std::string typo : {"extration", "camra", "mirrors", "lense", "formt", "acquisiton"}) {
    auto doc = contract_example();
    doc[typo] = json::object();
    expect_key_error(doc, typo);
  }
  auto doc = contract_example();
  doc["odometry_tool"] = {{"port", 5}};  // another tool's section
  doc["acquisition"] = {{"exposure_us", 500}};
  doc["notes"] = "mounted on the left";
  EXPECT_NO_THROW(parse_sensor_config(doc.dump(), "x.json"));
}

TEST(SensorConfig, FormatMustBeTheSupportedVersion) {
  auto doc = contract_example();
  doc["format"] = "omniprof-sensor/99";
  expect_key_error(doc, "format");
  try {
    parse_sensor_config(doc.dump(), "sensor.json");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("omniprof-sensor/1"), std::string::npos) << e.what();
  }
  doc["format"] = 1;
  expect_key_error(doc, "format");
  SensorConfig c = default_sensor_config();
  c.format = "omniprof-sensor/2";
  EXPECT_THROW(validate(c), ConfigError);
}

TEST(SensorConfig, ImageSidesAreBounded) {
  auto doc = contract_example();
  doc["camera"]["width"] = 100000;
  expect_key_error(doc, "camera.width");
  doc["camera"]["width"] = 1e20;  // out of range, not "not an integer"
  try {
    parse_sensor_config(doc.dump(), "sensor.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("expected an integer"), std::string::npos) << e.what();
  }
}

TEST(SensorConfig, ValidateRefusesNanOrScaledMounts) {
  SensorConfig c = default_sensor_config();
  c.mount.translation().x() = std::nan("");
  try {
    validate(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "mount.translation");
  }
  c = default_sensor_config();
  c.mount.linear() *= 2.0;  // scaled
  try {
    validate(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "mount.rotation");
  }
  c = default_sensor_config();
  c.mount.linear() = Eigen::Vector3d(1, 1, -1).asDiagonal();  // a reflection
  EXPECT_THROW(validate(c), ConfigError);
  c = default_sensor_config();
  c.mount.linear()(0, 1) = std::nan("");
  EXPECT_THROW(validate(c), ConfigError);
}

TEST(SensorConfig, SaveNeverWritesWhatLoadRefuses) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("omniprof_round_trip_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<SensorConfig> configs;
  configs.push_back(default_sensor_config());
  configs.push_back(default_sensor_config(64, 48));
  SensorConfig c = default_sensor_config(640, 480);
  c.camera.bit_depth = 12;
  c.fan_start_deg = 10;
  c.fan_end_deg = 10;
  c.extraction.r_max = 5000;
  c.mount.translation() = Eigen::Vector3d(1e-9, -2.5, 1e3);
  c.mount.linear() = Eigen::AngleAxisd(3.1, Eigen::Vector3d(0.2, -1, 0.4).normalized()).toRotationMatrix();
  configs.push_back(c);
  for (const SensorConfig& config : configs) {
    save_sensor_config(config, dir / "sensor.json");
    const SensorConfig back = load_sensor_config(dir / "sensor.json");
    EXPECT_EQ(to_json(back), to_json(config));
  }
  // What validate() refuses is never written: the previous file stays.
  SensorConfig bad = default_sensor_config();
  bad.mount.linear() *= 1.5;
  EXPECT_THROW(save_sensor_config(bad, dir / "sensor.json"), ConfigError);
  EXPECT_NO_THROW(load_sensor_config(dir / "sensor.json"));
  bad = default_sensor_config();
  bad.format = "omniprof-sensor/99";
  EXPECT_THROW(save_sensor_config(bad, dir / "other.json"), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(dir / "other.json"));
  std::filesystem::remove_all(dir);
}

TEST(SensorConfig, HostileFilesFailFastNamingTheFile) {
  std::string bomb = "a0: &a0 [1, 1]\n";
  for (int i = 1; i <= 40; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [*a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + "]\n";
  }
  bomb += "camera: {width: 64, height: 48, pixel_size: 7.0e-6}\n";
  try {
    parse_sensor_config(bomb, "bomb.yaml");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("bomb.yaml"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_sensor_config(std::filesystem::temp_directory_path()), IoError);
}
