// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include "omniprof/aravis/aravis_config.hpp"
#include "omniprof/core/errors.hpp"

using namespace omniprof;

namespace {
std::string key_of(const SourceOptions& o) {
  try {
    aravis_config_from_options("cam", o);
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "accepted";
}
}  // namespace

TEST(AravisConfig, OptionsMapOntoTheConfig) {
  const AravisConfig c = aravis_config_from_options("192.168.1.20", {{"pixel_format", "Mono12Packed"},
                                                                     {"width", "2320"},
                                                                     {"offset_y", "16"},
                                                                     {"exposure_us", "250.5"},
                                                                     {"trigger", "hardware"},
                                                                     {"trigger_activation", "FallingEdge"},
                                                                     {"strobe_line", "Line2"},
                                                                     {"packet_size", "8192"},
                                                                     {"packet_resend", "false"},
                                                                     {"buffer_count", "32"},
                                                                     {"reconnect_max_ms", "5000"}});
  EXPECT_EQ(c.device, "192.168.1.20");
  EXPECT_EQ(c.pixel_format, "Mono12Packed");
  EXPECT_EQ(c.width, 2320);
  EXPECT_EQ(c.height, 0);
  EXPECT_FALSE(c.offset_x);
  EXPECT_EQ(*c.offset_y, 16);
  EXPECT_DOUBLE_EQ(*c.exposure_us, 250.5);
  EXPECT_EQ(c.trigger, TriggerMode::Hardware);
  EXPECT_EQ(c.trigger_source, "Line1");
  EXPECT_EQ(c.strobe_line, "Line2");
  EXPECT_EQ(c.packet_size, 8192);
  EXPECT_FALSE(c.packet_resend);
  EXPECT_TRUE(c.packet_socket);
  EXPECT_EQ(c.buffer_count, 32);
  EXPECT_EQ(c.reconnect_max.count(), 5000);
}

TEST(AravisConfig, BadValuesNameTheirKey) {
  EXPECT_EQ(key_of({{"width", "wide"}}), "width");
  EXPECT_EQ(key_of({{"width", "-3"}}), "width");
  EXPECT_EQ(key_of({{"exposure_us", "nan"}}), "exposure_us");
  EXPECT_EQ(key_of({{"trigger", "sometimes"}}), "trigger");
  EXPECT_EQ(key_of({{"packet_resend", "maybe"}}), "packet_resend");
  EXPECT_EQ(key_of({{"buffer_count", "1"}}), "buffer_count");
  EXPECT_EQ(key_of({{"exposure", "3"}}), "exposure");
  EXPECT_EQ(key_of({{"reconnect_min_ms", "900"}, {"reconnect_max_ms", "100"}}), "reconnect_max_ms");
  EXPECT_THROW(aravis_config_from_options("", {}), ConfigError);
  EXPECT_EQ(parse_trigger_mode(to_string(TriggerMode::Software)), TriggerMode::Software);
}

TEST(AravisConfig, RangesAndSuggestionsComeFromTheReader) {
  EXPECT_EQ(key_of({{"width", "70000"}}), "width");
  EXPECT_EQ(key_of({{"width", "99999999999999999999"}}), "width");
  EXPECT_EQ(key_of({{"exposure_us", "-1"}}), "exposure_us");
  EXPECT_EQ(key_of({{"frame_rate", "0"}}), "frame_rate");
  try {
    aravis_config_from_options("cam", {{"exposure", "3"}});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'exposure_us'?"), std::string::npos) << e.what();
  }
}
