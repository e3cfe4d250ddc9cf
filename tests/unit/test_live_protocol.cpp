// SPDX-License-Identifier: BSD-3-Clause
// The live view's encodings without sockets: ROS 2 CDR bytes, the Foxglove JSON messages,
// [ADDR:]PORT, and which files the page's HTTP side may serve.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "foxglove_messages.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/ros2_cdr.hpp"
#include "omniprof/io/ros2_messages.hpp"
#include "omniprof/live/listen_address.hpp"
#include "static_files.hpp"

namespace {

using omniprof::CdrWriter;

TEST(Ros2Cdr, AlignsFromTheEndOfTheEncapsulationHeader) {
  std::vector<std::uint8_t> out{9, 9, 9};  // cleared by the writer
  CdrWriter w(out);
  w.write_u8(1);
  w.write_u32(0x04030201);
  w.write_string("ab");
  w.write_f64(1.0);
  const std::vector<std::uint8_t> expected{0, 1, 0, 0,               // CDR_LE
                                           1, 0, 0, 0,               // u8 + padding to 4
                                           1, 2, 3, 4,               // u32
                                           3, 0, 0, 0, 'a', 'b', 0,  // string with its NUL
                                           0,                        // padding to 8 (offset 15 -> 16)
                                           0, 0, 0, 0, 0,   0,   0xf0, 0x3f};
  EXPECT_EQ(out, expected);
}

TEST(Ros2Messages, CompressedImageIsHeaderFormatAndBytes) {
  std::vector<std::uint8_t> out;
  const std::vector<std::uint8_t> jpeg{0xff, 0xd8, 0xff};
  omniprof::encode_compressed_image(out, {1'500'000'000, "s"}, "jpeg", jpeg);
  const std::vector<std::uint8_t> expected{0,    1,    0,    0,    1,    0,    0,   0,  // sec 1
                                           0x00, 0x65, 0xcd, 0x1d,                      // nanosec 5e8
                                           2,    0,    0,    0,    's',  0,    0,   0,  // frame_id
                                           5,    0,    0,    0,    'j',  'p',  'e', 'g',
                                           0,    0,    0,    0,  // format
                                           3,    0,    0,    0,    0xff, 0xd8, 0xff};
  EXPECT_EQ(out, expected);
}

TEST(Ros2Messages, NegativeStampsKeepNanosecondsInRange) {
  std::vector<std::uint8_t> out;
  omniprof::encode_compressed_image(out, {-1, ""}, "png", {});
  std::int32_t sec = 0;
  std::uint32_t nsec = 0;
  std::memcpy(&sec, out.data() + 4, 4);
  std::memcpy(&nsec, out.data() + 8, 4);
  EXPECT_EQ(sec, -1);
  EXPECT_EQ(nsec, 999'999'999U);
}

TEST(Ros2Messages, PointCloud2CarriesTheFilesRecord) {
  std::vector<omniprof::CloudPoint> pts(2);
  pts[1].x = 1.5F;
  pts[1].ray = 77;
  pts[1].time_ns = 2'500'000'000;
  std::vector<std::uint8_t> out;
  omniprof::encode_point_cloud2(out, {0, "sensor"}, pts);
  const std::uint32_t step = omniprof::cloud_point_step();
  EXPECT_EQ(step, 36U);  // x y z intensity ray frame range_sigma (4 bytes each), time (8)
  // The data sequence ends 1 byte (is_dense) before the message end.
  ASSERT_GT(out.size(), 2 * step + 1);
  const std::uint8_t* second = out.data() + out.size() - 1 - step;
  float x = 0;
  std::int32_t ray = 0;
  double time = 0;
  std::memcpy(&x, second, 4);
  std::memcpy(&ray, second + 16, 4);
  std::memcpy(&time, second + 28, 8);
  EXPECT_EQ(x, 1.5F);
  EXPECT_EQ(ray, 77);
  EXPECT_EQ(time, 2.5);
  EXPECT_EQ(out.back(), 1);  // is_dense
  const auto fields = omniprof::cloud_point_fields();
  ASSERT_EQ(fields.size(), 8U);
  EXPECT_EQ(fields[7].name, "time");
  EXPECT_EQ(fields[7].offset, 28U);
  EXPECT_EQ(fields[7].datatype, omniprof::PointFieldType::Float64);
  EXPECT_NE(omniprof::kPointCloud2Type.definition.find("MSG: sensor_msgs/PointField"),
            std::string_view::npos);
  EXPECT_EQ(omniprof::kTfMessageType.name, "tf2_msgs/msg/TFMessage");
}

TEST(ListenAddress, ParsesPortsAndAddresses) {
  EXPECT_EQ(omniprof::parse_listen_address("9000").address, "127.0.0.1");
  EXPECT_EQ(omniprof::parse_listen_address("9000").port, 9000);
  EXPECT_EQ(omniprof::parse_listen_address("0.0.0.0:80").address, "0.0.0.0");
  EXPECT_EQ(omniprof::parse_listen_address("[::1]:8765").address, "::1");
  for (const char* bad : {"", "x", "70000", "host:80", "1.2.3.4:", ":-1", "80 "}) {
    EXPECT_THROW(omniprof::parse_listen_address(bad), omniprof::ConfigError) << bad;
  }
}

TEST(FoxgloveMessages, ParsesSubscribeAndUnsubscribe) {
  using omniprof::live::parse_client_message;
  const auto sub = parse_client_message(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":1}]})");
  ASSERT_TRUE(sub.error.empty()) << sub.error;
  ASSERT_EQ(sub.subscribe.size(), 1U);
  EXPECT_EQ(sub.subscribe[0].id, 3U);
  EXPECT_EQ(sub.subscribe[0].channel, 1U);
  EXPECT_EQ(parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[3,4]})").unsubscribe.size(), 2U);
  for (const char* bad : {"{", "[]", R"({"op":1})", R"({"op":"advertise"})",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"unsubscribe","subscriptionIds":["a"]})"}) {
    EXPECT_FALSE(parse_client_message(bad).error.empty()) << bad;
  }
  const auto info = nlohmann::json::parse(omniprof::live::server_info_json("omniprof", "1"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_TRUE(info["capabilities"].is_array());
}

TEST(StaticFiles, ServesOnlyPlainNamesUnderTheRoot) {
  const auto root = std::filesystem::temp_directory_path() / ("live_static_" + std::to_string(::getpid()));
  std::filesystem::create_directories(root / "sub");
  std::ofstream(root / "index.html") << "<p>";
  std::ofstream(root / "sub" / "a.css") << "p{}";
  std::ofstream(root / ".hidden") << "x";
  using omniprof::live::load_static_file;
  EXPECT_EQ(load_static_file(root, "/")->body, "<p>");
  EXPECT_EQ(load_static_file(root, "/sub/a.css?x=1")->content_type, "text/css; charset=utf-8");
  for (const char* bad :
       {"/../etc/passwd", "/sub/../../x", "/.hidden", "/%2e%2e/x", "/sub", "relative", "/nope"}) {
    EXPECT_FALSE(load_static_file(root, bad).has_value()) << bad;
  }
  std::filesystem::remove_all(root);
}

}  // namespace
