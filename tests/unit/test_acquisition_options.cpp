// SPDX-License-Identifier: BSD-3-Clause
// The capture config file's "acquisition" object, in JSON and in YAML.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "omniprof/acquisition/acquisition_options.hpp"
#include "omniprof/acquisition/exposure_options.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/sensor_config.hpp"
#include "omniprof/io/sensor_file.hpp"

namespace omniprof {
namespace {

namespace fs = std::filesystem;

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(AcquisitionOptions, JsonValuesBecomeSourceOptionText) {
  const auto path = write_file("acq.json", R"({"format": "omniprof-sensor/1",
      "acquisition": {"exposure_us": 500, "gain_db": 2.5, "packet_socket": false, "pixel_format": "Mono12Packed"}})");
  const SourceOptions o = load_acquisition_options(path);
  EXPECT_EQ(o.at("exposure_us"), "500");
  EXPECT_EQ(o.at("gain_db"), "2.5");
  EXPECT_EQ(o.at("packet_socket"), "false");
  EXPECT_EQ(o.at("pixel_format"), "Mono12Packed");
  fs::remove(path);
}

TEST(AcquisitionOptions, YamlGivesTheSameOptionsAndStaysASensorFile) {
  const std::string sensor = to_json(default_sensor_config());
  const auto json_path =
      write_file("acq2.json", sensor.substr(0, sensor.rfind('}')) +
                                  R"(, "acquisition": {"exposure_us": 500, "trigger": "software"}})");
  const auto yaml_path = write_file("acq.yaml",
                                    "format: omniprof-sensor/1\n"
                                    "camera: {width: 2320, height: 1728, pixel_size: 7.0e-6}\n"
                                    "acquisition:\n  exposure_us: 500\n  trigger: software\n");
  EXPECT_EQ(load_acquisition_options(json_path), load_acquisition_options(yaml_path));
  EXPECT_NO_THROW(load_sensor_config(json_path));  // the extra object does not disturb the sensor keys
  fs::remove(json_path);
  fs::remove(yaml_path);
}

TEST(AcquisitionOptions, NoAcquisitionObjectMeansNoOptions) {
  const auto path = write_file("plain.json", to_json(default_sensor_config()));
  EXPECT_TRUE(load_acquisition_options(path).empty());
  fs::remove(path);
}

TEST(AcquisitionOptions, BadFilesAreErrorsThatNameTheProblem) {
  EXPECT_THROW(load_acquisition_options("/nonexistent/omniprof.yaml"), IoError);
  const auto broken = write_file("broken.json", R"({"acquisition": {"exposure_us": )");
  EXPECT_THROW(load_acquisition_options(broken), FormatError);
  const auto nested = write_file("nested.yaml", "acquisition:\n  roi: [1, 2]\n");
  try {
    load_acquisition_options(nested);
    FAIL() << "a list value was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "acquisition.roi");
  }
  const auto scalar = write_file("scalar.json", R"({"acquisition": 3})");
  EXPECT_THROW(load_acquisition_options(scalar), ConfigError);
  for (const auto& p : {broken, nested, scalar}) fs::remove(p);
}

TEST(AcquisitionOptions, AMisspeltSectionIsAnErrorNotNoOptions) {
  const auto path = write_file("typo.yaml", "acquisiton:\n  exposure_us: 500\n");
  try {
    load_acquisition_options(path);
    FAIL() << "the misspelt section read as no options";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "acquisiton");
    EXPECT_NE(std::string(e.what()).find("did you mean 'acquisition'?"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

}  // namespace
}  // namespace omniprof

namespace omniprof {
namespace {

TEST(ExposureOptions, YamlExposureObjectWithStrictKeys) {
  const auto path = write_file("exp.yaml",
                               "format: omniprof-sensor/1\n"
                               "exposure: {mode: auto, target: 0.8, range: [20, 8000], rays: [100, 900]}\n");
  const ExposureControlConfig c = load_exposure_config(path);
  EXPECT_EQ(c.mode, ExposureMode::Auto);
  EXPECT_DOUBLE_EQ(c.target, 0.8);
  EXPECT_DOUBLE_EQ(c.min_us, 20);
  EXPECT_DOUBLE_EQ(c.max_us, 8000);
  EXPECT_EQ(c.ray_end, 900);
  const auto typo = write_file("exp2.yaml", "exposure: {mode: auto, targte: 0.8}\n");
  try {
    load_exposure_config(typo);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("exposure.targte"), std::string::npos) << e.what();
  }
  const auto bad = write_file("exp3.yaml", "exposure: {target: 1.5}\n");
  EXPECT_THROW(load_exposure_config(bad), ConfigError);
  const auto section = write_file("exp4.yaml", "exposur: {mode: auto}\n");
  EXPECT_THROW(load_exposure_config(section), ConfigError);  // near miss of the section's name
  ExposureControlConfig range;
  parse_exposure_range("50:5000", range);
  EXPECT_DOUBLE_EQ(range.max_us, 5000);
  EXPECT_THROW(parse_exposure_range("5000:50", range), ConfigError);
  EXPECT_THROW(parse_exposure_range("fast", range), ConfigError);
  for (const auto& p : {path, typo, bad, section}) fs::remove(p);
}

}  // namespace
}  // namespace omniprof
