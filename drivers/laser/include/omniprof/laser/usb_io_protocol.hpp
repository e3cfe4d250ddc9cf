// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The control-transfer protocol of OmniProf USB IO boards (docs/lasers.md,
// "USB IO board protocol"): vendor requests on endpoint 0 to read the board's
// identity, drive digital outputs and read digital inputs. Pure encoding and
// decoding, no libusb, so it is tested without hardware.
#include <array>
#include <cstdint>
#include <span>

namespace omniprof::usb_io {

inline constexpr std::uint8_t kRequestTypeOut = 0x40;  ///< vendor, device, host to device
inline constexpr std::uint8_t kRequestTypeIn = 0xC0;   ///< vendor, device, device to host
inline constexpr std::uint8_t kGetInfo = 0x01;
inline constexpr std::uint8_t kSetOutputs = 0x02;
inline constexpr std::uint8_t kGetState = 0x03;
inline constexpr std::array<std::uint8_t, 4> kMagic{'O', 'P', 'I', 'O'};
inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kInfoLength = 8;
inline constexpr std::size_t kStateLength = 4;
inline constexpr int kMaxLines = 16;

/// The setup packet of one control transfer (USB 2.0 section 9.3).
struct ControlRequest {
  std::uint8_t request_type = 0;
  std::uint8_t request = 0;
  std::uint16_t value = 0;
  std::uint16_t index = 0;
  std::uint16_t length = 0;  ///< bytes of the data stage
  bool operator==(const ControlRequest&) const = default;
};

struct BoardInfo {
  std::uint8_t version = 0;
  std::uint8_t outputs = 0;  ///< digital output lines, numbered from 0
  std::uint8_t inputs = 0;   ///< digital input lines, numbered from 0
  std::uint8_t flags = 0;    ///< reserved, 0
};

struct IoState {
  std::uint16_t outputs = 0;  ///< bit n = level of output n
  std::uint16_t inputs = 0;   ///< bit n = level of input n
};

ControlRequest get_info_request();
/// Sets the outputs selected by `mask` to the bits of `levels`; the others keep their level.
ControlRequest set_outputs_request(std::uint16_t mask, std::uint16_t levels);
ControlRequest get_state_request();

/// Throws DeviceError for a wrong length, magic or protocol version.
BoardInfo decode_info(std::span<const std::uint8_t> data);
/// Throws DeviceError for a wrong length.
IoState decode_state(std::span<const std::uint8_t> data);
/// What a board answers; used by tests and board firmware alike.
std::array<std::uint8_t, kInfoLength> encode_info(const BoardInfo& info);
std::array<std::uint8_t, kStateLength> encode_state(const IoState& state);

}  // namespace omniprof::usb_io
