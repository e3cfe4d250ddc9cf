// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A USB digital IO board speaking the protocol of usb_io_protocol.hpp, through
// libusb-1.0: found by vendor and product id, interface claimed for as long as
// the object lives.
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "omniprof/laser/usb_io_protocol.hpp"

namespace omniprof {

struct UsbIoBoardConfig {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string serial;  ///< empty: the first board with the ids
  int interface_number = 0;
  std::chrono::milliseconds timeout{500};
};

class UsbIoBoard {
 public:
  /// Throws DeviceError: no such board (naming the ids and what was scanned),
  /// permission denied (with the udev remedy), interface busy (another program).
  explicit UsbIoBoard(UsbIoBoardConfig config);
  ~UsbIoBoard();
  UsbIoBoard(const UsbIoBoard&) = delete;
  UsbIoBoard& operator=(const UsbIoBoard&) = delete;

  const usb_io::BoardInfo& info() const { return info_; }
  const std::string& serial() const { return serial_; }
  /// "usb:1209:4f50" (plus the serial when one was asked for).
  std::string describe() const;
  /// Throws DeviceLostError when the board went away.
  void set_outputs(std::uint16_t mask, std::uint16_t levels);
  usb_io::IoState read_state();

 private:
  struct Handle;
  void transfer_out(const usb_io::ControlRequest& request);
  std::size_t transfer_in(const usb_io::ControlRequest& request, std::uint8_t* data);

  UsbIoBoardConfig config_;
  std::mutex mutex_;
  std::unique_ptr<Handle> handle_;
  usb_io::BoardInfo info_;
  std::string serial_;
};

/// "1209:4f50" -> ids; throws ConfigError naming `key`.
std::pair<std::uint16_t, std::uint16_t> parse_usb_ids(const std::string& text, const std::string& key);

}  // namespace omniprof
