// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/usb_io_protocol.hpp"

#include <algorithm>
#include <string>

#include "omniprof/core/errors.hpp"

namespace omniprof::usb_io {

ControlRequest get_info_request() { return {kRequestTypeIn, kGetInfo, 0, 0, kInfoLength}; }

ControlRequest set_outputs_request(std::uint16_t mask, std::uint16_t levels) {
  return {kRequestTypeOut, kSetOutputs, static_cast<std::uint16_t>(levels & mask), mask, 0};
}

ControlRequest get_state_request() { return {kRequestTypeIn, kGetState, 0, 0, kStateLength}; }

BoardInfo decode_info(std::span<const std::uint8_t> data) {
  if (data.size() != kInfoLength) {
    throw DeviceError("USB IO board: info reply of " + std::to_string(data.size()) + " bytes, expected " +
                      std::to_string(kInfoLength));
  }
  if (!std::equal(kMagic.begin(), kMagic.end(), data.begin())) {
    throw DeviceError("USB IO board: info reply lacks the 'OPIO' magic (not an OmniProf IO board?)");
  }
  const BoardInfo info{data[4], data[5], data[6], data[7]};
  if (info.version != kProtocolVersion) {
    throw DeviceError("USB IO board: protocol version " + std::to_string(info.version) +
                      ", this program speaks " + std::to_string(kProtocolVersion));
  }
  if (info.outputs > kMaxLines || info.inputs > kMaxLines) {
    throw DeviceError("USB IO board: claims more than 16 lines");
  }
  return info;
}

IoState decode_state(std::span<const std::uint8_t> data) {
  if (data.size() != kStateLength) {
    throw DeviceError("USB IO board: state reply of " + std::to_string(data.size()) + " bytes, expected " +
                      std::to_string(kStateLength));
  }
  return {static_cast<std::uint16_t>(data[0] | (data[1] << 8)),
          static_cast<std::uint16_t>(data[2] | (data[3] << 8))};
}

std::array<std::uint8_t, kInfoLength> encode_info(const BoardInfo& info) {
  return {kMagic[0], kMagic[1], kMagic[2], kMagic[3], info.version, info.outputs, info.inputs, info.flags};
}

std::array<std::uint8_t, kStateLength> encode_state(const IoState& state) {
  return {static_cast<std::uint8_t>(state.outputs & 0xFF), static_cast<std::uint8_t>(state.outputs >> 8),
          static_cast<std::uint8_t>(state.inputs & 0xFF), static_cast<std::uint8_t>(state.inputs >> 8)};
}

}  // namespace omniprof::usb_io
