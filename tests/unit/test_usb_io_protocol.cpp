// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <vector>

#include "omniprof/core/errors.hpp"
#include "omniprof/laser/usb_io_board.hpp"
#include "omniprof/laser/usb_io_protocol.hpp"

using namespace omniprof;
using namespace omniprof::usb_io;

TEST(UsbIoProtocol, RequestsAreVendorControlTransfers) {
  EXPECT_EQ(get_info_request(), (ControlRequest{0xC0, 0x01, 0, 0, 8}));
  EXPECT_EQ(get_state_request(), (ControlRequest{0xC0, 0x03, 0, 0, 4}));
  // Levels outside the mask are never sent: a stray bit cannot switch another line.
  EXPECT_EQ(set_outputs_request(0x0001, 0xFFFF), (ControlRequest{0x40, 0x02, 0x0001, 0x0001, 0}));
  EXPECT_EQ(set_outputs_request(0x0005, 0x0004), (ControlRequest{0x40, 0x02, 0x0004, 0x0005, 0}));
}

TEST(UsbIoProtocol, InfoRoundTripAndValidation) {
  const BoardInfo info{1, 4, 2, 0};
  const auto bytes = encode_info(info);
  EXPECT_EQ(bytes[0], 'O');
  EXPECT_EQ(bytes[3], 'O');
  const BoardInfo back = decode_info(bytes);
  EXPECT_EQ(back.version, 1);
  EXPECT_EQ(back.outputs, 4);
  EXPECT_EQ(back.inputs, 2);
  auto wrong = bytes;
  wrong[1] = 'X';
  EXPECT_THROW(decode_info(wrong), DeviceError);
  wrong = bytes;
  wrong[4] = 2;
  EXPECT_THROW(decode_info(wrong), DeviceError);
  wrong = bytes;
  wrong[5] = 17;
  EXPECT_THROW(decode_info(wrong), DeviceError);
  EXPECT_THROW(decode_info(std::span<const std::uint8_t>(bytes.data(), 7)), DeviceError);
}

TEST(UsbIoProtocol, StateIsLittleEndian) {
  const std::vector<std::uint8_t> bytes{0x01, 0x80, 0x02, 0x00};
  const IoState s = decode_state(bytes);
  EXPECT_EQ(s.outputs, 0x8001);
  EXPECT_EQ(s.inputs, 0x0002);
  const auto again = encode_state(s);
  EXPECT_TRUE(std::equal(again.begin(), again.end(), bytes.begin()));
  EXPECT_THROW(decode_state(std::span<const std::uint8_t>(bytes.data(), 3)), DeviceError);
}

TEST(UsbIoProtocol, IdsParse) {
  EXPECT_EQ(parse_usb_ids("1209:4f50", "laser"), (std::pair<std::uint16_t, std::uint16_t>{0x1209, 0x4F50}));
  EXPECT_THROW(parse_usb_ids("1209", "laser"), ConfigError);
  EXPECT_THROW(parse_usb_ids("12g9:0001", "laser"), ConfigError);
  EXPECT_THROW(parse_usb_ids("12345:0001", "laser"), ConfigError);
}

TEST(UsbIoBoard, AbsentBoardNamesTheIds) {
  UsbIoBoardConfig config;
  config.vendor_id = 0xFFFE;
  config.product_id = 0x0042;
  try {
    UsbIoBoard board(config);
    FAIL() << "a board with these ids exists";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("fffe:0042"), std::string::npos) << e.what();
  }
}
