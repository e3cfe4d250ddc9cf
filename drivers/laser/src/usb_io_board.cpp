// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/laser/usb_io_board.hpp"

#include <fmt/format.h>
#include <libusb.h>

#include <array>
#include <charconv>

#include "omniprof/core/errors.hpp"

namespace omniprof {

struct UsbIoBoard::Handle {
  libusb_context* context = nullptr;
  libusb_device_handle* device = nullptr;
  int claimed = -1;
  ~Handle() {
    if (device != nullptr && claimed >= 0) libusb_release_interface(device, claimed);
    if (device != nullptr) libusb_close(device);
    if (context != nullptr) libusb_exit(context);
  }
};

namespace {

std::string ids_text(const UsbIoBoardConfig& c) {
  return fmt::format("{:04x}:{:04x}", c.vendor_id, c.product_id);
}

std::string usb_error(int code) {
  return std::string(libusb_error_name(code)) + " (" + libusb_strerror(code) + ")";
}

std::string permission_hint(const UsbIoBoardConfig& c) {
  return fmt::format(
      "permission denied opening USB device {}: install a udev rule granting access, e.g. "
      "SUBSYSTEM==\"usb\", ATTR{{idVendor}}==\"{:04x}\", ATTR{{idProduct}}==\"{:04x}\", MODE=\"0660\", "
      "GROUP=\"plugdev\" (docs/lasers.md), then replug the board",
      ids_text(c), c.vendor_id, c.product_id);
}

}  // namespace

std::pair<std::uint16_t, std::uint16_t> parse_usb_ids(const std::string& text, const std::string& key) {
  const auto colon = text.find(':');
  auto hex = [&](std::string_view s) {
    unsigned value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value, 16);
    if (s.empty() || s.size() > 4 || ec != std::errc() || end != s.data() + s.size()) {
      throw ConfigError(key, "'" + text + "' is not VID:PID in hexadecimal (e.g. 1209:4f50)");
    }
    return static_cast<std::uint16_t>(value);
  };
  if (colon == std::string::npos)
    throw ConfigError(key, "'" + text + "' is not VID:PID in hexadecimal (e.g. 1209:4f50)");
  return {hex(std::string_view(text).substr(0, colon)), hex(std::string_view(text).substr(colon + 1))};
}

UsbIoBoard::UsbIoBoard(UsbIoBoardConfig config)
    : config_(std::move(config)), handle_(std::make_unique<Handle>()) {
  if (const int rc = libusb_init(&handle_->context); rc != 0) {
    handle_->context = nullptr;
    throw DeviceError("USB: cannot initialise libusb: " + usb_error(rc));
  }
  libusb_device** list = nullptr;
  const ssize_t count = libusb_get_device_list(handle_->context, &list);
  if (count < 0) throw DeviceError("USB: cannot list devices: " + usb_error(static_cast<int>(count)));
  int open_error = 0;
  int matching = 0;
  for (ssize_t i = 0; i < count && handle_->device == nullptr; ++i) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(list[i], &d) != 0) continue;
    if (d.idVendor != config_.vendor_id || d.idProduct != config_.product_id) continue;
    ++matching;
    libusb_device_handle* h = nullptr;
    if (const int rc = libusb_open(list[i], &h); rc != 0) {
      open_error = rc;
      continue;
    }
    std::array<unsigned char, 128> serial{};
    int n = 0;
    if (d.iSerialNumber != 0)
      n = libusb_get_string_descriptor_ascii(h, d.iSerialNumber, serial.data(), serial.size());
    const std::string found =
        n > 0 ? std::string(reinterpret_cast<const char*>(serial.data()), static_cast<std::size_t>(n)) : "";
    if (!config_.serial.empty() && found != config_.serial) {
      libusb_close(h);
      continue;
    }
    handle_->device = h;
    serial_ = found;
  }
  libusb_free_device_list(list, 1);
  if (handle_->device == nullptr) {
    if (open_error == LIBUSB_ERROR_ACCESS) throw DeviceError(permission_hint(config_));
    if (open_error != 0)
      throw DeviceError(
          fmt::format("USB device {}: cannot open: {}", ids_text(config_), usb_error(open_error)));
    throw DeviceError(fmt::format("USB device {}{} not found ({} USB devices present, {} with these ids){}",
                                  ids_text(config_),
                                  config_.serial.empty() ? "" : " serial " + config_.serial, count, matching,
                                  count == 0 ? "; is /dev/bus/usb visible to this process?" : ""));
  }
  libusb_set_auto_detach_kernel_driver(handle_->device, 1);
  if (const int rc = libusb_claim_interface(handle_->device, config_.interface_number); rc != 0) {
    if (rc == LIBUSB_ERROR_BUSY) {
      throw DeviceError(
          fmt::format("USB device {}: interface {} is busy (claimed by another program or driver)",
                      ids_text(config_), config_.interface_number));
    }
    if (rc == LIBUSB_ERROR_ACCESS) throw DeviceError(permission_hint(config_));
    throw DeviceError(fmt::format("USB device {}: cannot claim interface {}: {}", ids_text(config_),
                                  config_.interface_number, usb_error(rc)));
  }
  handle_->claimed = config_.interface_number;
  std::array<std::uint8_t, usb_io::kInfoLength> data{};
  const std::size_t n = transfer_in(usb_io::get_info_request(), data.data());
  info_ = usb_io::decode_info(std::span<const std::uint8_t>(data.data(), n));
}

UsbIoBoard::~UsbIoBoard() = default;

std::string UsbIoBoard::describe() const {
  return "usb:" + ids_text(config_) + (config_.serial.empty() ? "" : "?serial=" + config_.serial);
}

void UsbIoBoard::transfer_out(const usb_io::ControlRequest& r) {
  const int rc = libusb_control_transfer(handle_->device, r.request_type, r.request, r.value, r.index,
                                         nullptr, 0, static_cast<unsigned>(config_.timeout.count()));
  if (rc == LIBUSB_ERROR_NO_DEVICE) throw DeviceLostError(describe() + ": board disconnected");
  if (rc < 0) throw DeviceError(describe() + ": control transfer failed: " + usb_error(rc));
}

std::size_t UsbIoBoard::transfer_in(const usb_io::ControlRequest& r, std::uint8_t* data) {
  const int rc = libusb_control_transfer(handle_->device, r.request_type, r.request, r.value, r.index, data,
                                         r.length, static_cast<unsigned>(config_.timeout.count()));
  if (rc == LIBUSB_ERROR_NO_DEVICE) throw DeviceLostError(describe() + ": board disconnected");
  if (rc < 0) throw DeviceError(describe() + ": control transfer failed: " + usb_error(rc));
  return static_cast<std::size_t>(rc);
}

void UsbIoBoard::set_outputs(std::uint16_t mask, std::uint16_t levels) {
  const std::lock_guard lock(mutex_);
  transfer_out(usb_io::set_outputs_request(mask, levels));
}

usb_io::IoState UsbIoBoard::read_state() {
  const std::lock_guard lock(mutex_);
  std::array<std::uint8_t, usb_io::kStateLength> data{};
  const std::size_t n = transfer_in(usb_io::get_state_request(), data.data());
  return usb_io::decode_state(std::span<const std::uint8_t>(data.data(), n));
}

}  // namespace omniprof
