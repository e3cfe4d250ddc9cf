// SPDX-License-Identifier: BSD-3-Clause
// The one settings reader: document limits, dotted keys, types, ranges, unknown keys.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "config_document.hpp"
#include "config_reader.hpp"
#include "known_names.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

using nlohmann::json;

// The ConfigError `read` throws, or a failure.
template <class Read>
ConfigError config_error(Read read) {
  try {
    read();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", "");
}

template <class Read>
std::string format_error(Read read) {
  try {
    read();
  } catch (const FormatError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no FormatError";
  return "";
}

// Each level doubles the values the one below expands to: 2^30 at the last.
std::string alias_bomb() {
  std::string yaml = "a0: &a0 [x, x]\n";
  for (int i = 1; i <= 30; ++i) {
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [*a" + std::to_string(i - 1) + ", *a" +
            std::to_string(i - 1) + "]\n";
  }
  return yaml;
}

TEST(ConfigDocument, YamlAliasBombFailsFast) {
  const std::string message =
      format_error([] { parse_config_document(alias_bomb(), "bomb.yaml", "sensor file"); });
  EXPECT_NE(message.find("bomb.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("alias"), std::string::npos) << message;
}

TEST(ConfigDocument, ModestAliasesStillWork) {
  const json doc = parse_config_document("base: &b {x: 1}\nother: *b\n", "a.yaml", "scene file");
  EXPECT_EQ(doc["other"]["x"], 1);
}

TEST(ConfigDocument, DeepNestingIsRefused) {
  const std::string deep_json = "{\"a\": " + std::string(1000, '[') + std::string(1000, ']') + "}";
  EXPECT_NE(
      format_error([&] { parse_config_document(deep_json, "deep.json", "sensor file"); }).find("deeper"),
      std::string::npos);
  const std::string deep_yaml = "a: " + std::string(100, '[') + std::string(100, ']') + "\n";
  EXPECT_NE(
      format_error([&] { parse_config_document(deep_yaml, "deep.yaml", "sensor file"); }).find("deeper"),
      std::string::npos);
}

TEST(ConfigDocument, SizeIsCappedBeforeParsing) {
  ConfigLimits limits;
  limits.max_bytes = 16;
  const std::string message = format_error(
      [&] { parse_config_document("{\"a\": \"0123456789abcdef\"}", "big.json", "sensor file", limits); });
  EXPECT_NE(message.find("larger than"), std::string::npos) << message;
}

TEST(ConfigDocument, FilesAreReadBoundedAndDirectoriesNamed) {
  ConfigLimits limits;
  limits.max_bytes = 1 << 20;
  // /dev/zero never ends: the cap stops the read.
  EXPECT_NE(format_error([&] { load_config_document("/dev/zero", "sensor file", limits); }).find("/dev/zero"),
            std::string::npos);
  try {
    load_config_document(std::filesystem::temp_directory_path(), "sensor file");
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
  }
}

TEST(ConfigDocument, YamlIntegersTooLargeStayNumbersNotWrapped) {
  const json doc = parse_config_document("width: 99999999999999999999\n", "a.yaml", "sensor file");
  const ConfigError e = config_error([&] { ConfigNode(doc, "").at("width").integer(); });
  EXPECT_EQ(e.key(), "width");
  EXPECT_NE(std::string(e.what()).find("1e+20"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find("-9223372036854775808"), std::string::npos) << e.what();
}

TEST(ConfigDocument, YamlNonFiniteNumbersAreNumbers) {
  const json doc = parse_config_document("a: .nan\nb: -.inf\nc: '3'\n", "a.yaml", "scene file");
  EXPECT_TRUE(std::isnan(doc["a"].get<double>()));
  EXPECT_TRUE(std::isinf(doc["b"].get<double>()));
  EXPECT_TRUE(doc["c"].is_string());  // quoted stays text
}

TEST(ConfigReader, ErrorsNameTheFullDottedKey) {
  const json doc = json::parse(R"({"strips": {"laths": [{"distance": 1}, {"distance": "far"}]}})");
  const ConfigNode root(doc, "");
  const ConfigError e = config_error([&] { root.at("strips").at("laths")[1].at("distance").number(); });
  EXPECT_EQ(e.key(), "strips.laths[1].distance");
  EXPECT_EQ(config_error([&] { root.at("strips").at("depth"); }).key(), "strips.depth");
}

TEST(ConfigReader, UnknownKeysAreNamedWithTheNearestKnownOne) {
  const json doc = json::parse(R"({"extraction": {"treshold": 5}})");
  const ConfigError e = config_error([&] {
    ConfigNode(doc, "").at("extraction").expect_keys({"rays", "threshold", "r_min", "r_max"});
  });
  EXPECT_EQ(e.key(), "extraction.treshold");
  EXPECT_NE(std::string(e.what()).find("did you mean 'extraction.threshold'?"), std::string::npos)
      << e.what();
  const json far = json::parse(R"({"zzzzzz": 1})");
  const ConfigError listed = config_error([&] { ConfigNode(far, "").expect_keys({"rays", "threshold"}); });
  EXPECT_NE(std::string(listed.what()).find("known: rays, threshold"), std::string::npos) << listed.what();
}

TEST(ConfigReader, NumbersMustBeFiniteAndInRange) {
  const json doc = {{"nan", std::nan("")}, {"big", 1e300}, {"text", "3"}, {"ok", 2.5}};
  const ConfigNode root(doc, "");
  EXPECT_NE(std::string(config_error([&] { root.at("nan").number(); }).what()).find("not finite"),
            std::string::npos);
  const ConfigError range = config_error([&] { root.at("big").number({0, 10}); });
  EXPECT_NE(std::string(range.what()).find("between 0 and 10, got 1e+300"), std::string::npos)
      << range.what();
  EXPECT_EQ(config_error([&] { root.at("text").number(); }).key(), "text");  // a typed document: "3" is text
  EXPECT_DOUBLE_EQ(root.at("ok").number({0, 10}), 2.5);
}

TEST(ConfigReader, IntegersDistinguishTypeFromRange) {
  const json doc = {{"half", 2.5}, {"huge", 1e20}, {"neg", -3}, {"u", 18446744073709551615ULL}, {"ok", 7.0}};
  const ConfigNode root(doc, "");
  EXPECT_NE(std::string(config_error([&] { root.at("half").integer(); }).what()).find("expected an integer"),
            std::string::npos);
  const std::string huge = config_error([&] { root.at("huge").integer(); }).what();
  EXPECT_NE(huge.find("must be an integer between"), std::string::npos) << huge;
  const std::string neg = config_error([&] { root.at("neg").integer({0, 10}); }).what();
  EXPECT_NE(neg.find("between 0 and 10, got -3"), std::string::npos) << neg;
  EXPECT_EQ(config_error([&] { root.at("u").integer(); }).key(), "u");
  EXPECT_EQ(root.at("ok").integer(), 7);
}

TEST(ConfigReader, TextScalarsFromAUriQuery) {
  const json doc = ConfigNode::options_document({{"n", "12"}, {"x", "0.5"}, {"b", "off"}, {"bad", "12abc"}});
  const ConfigNode q(doc, "", ConfigNode::Scalars::Text);
  EXPECT_EQ(q.at("n").integer(), 12);
  EXPECT_DOUBLE_EQ(q.at("x").number(), 0.5);
  EXPECT_FALSE(q.at("b").boolean());
  EXPECT_EQ(config_error([&] { q.at("bad").integer(); }).key(), "bad");
  EXPECT_EQ(config_error([&] { q.at("bad").number(); }).key(), "bad");
  EXPECT_EQ(config_error([&] { q.at("x").boolean(); }).key(), "x");
  const ConfigError range = config_error([&] { q.at("n").integer({0, 10}); });
  EXPECT_NE(std::string(range.what()).find("got 12"), std::string::npos) << range.what();
}

TEST(ConfigReader, ArraysOfNAndChoices) {
  const json doc = json::parse(R"({"v": [1, 2, 3], "kind": "cylindre", "empty": []})");
  const ConfigNode root(doc, "");
  EXPECT_EQ((root.at("v").numbers_of<3>()), (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(config_error([&] { root.at("v").numbers_of<2>(); }).key(), "v");
  EXPECT_EQ(config_error([&] { root.at("empty").numbers(); }).key(), "empty");
  const ConfigError e = config_error([&] { root.at("kind").choice({"box", "cylinder"}); });
  EXPECT_NE(std::string(e.what()).find("did you mean 'cylinder'?"), std::string::npos) << e.what();
}

TEST(ConfigReader, OptionalReadsKeepTheDefault) {
  const json doc = json::parse(R"({"a": 3})");
  const ConfigNode root(doc, "");
  int a = 1;
  int b = 2;
  root.read("a", a);
  root.read("b", b);
  EXPECT_EQ(a, 3);
  EXPECT_EQ(b, 2);
}

TEST(ConfigReader, SourceGoesIntoTheMessageOnce) {
  const ConfigError e = config_error(
      [] { with_config_source("scene.json", [] { throw ConfigError("render.bit_depth", "bad"); }); });
  EXPECT_EQ(e.key(), "render.bit_depth");
  EXPECT_STREQ(e.what(), "render.bit_depth: scene.json: bad");
}

TEST(ConfigReader, EditDistance) {
  EXPECT_EQ(edit_distance("extration", "extraction"), 1U);
  EXPECT_EQ(edit_distance("", "abc"), 3U);
  EXPECT_EQ(nearest_name("lazer", {"laser", "lens"}), "laser");
  EXPECT_FALSE(nearest_name("odometry", {"laser", "lens"}));
}

}  // namespace
}  // namespace omniprof
