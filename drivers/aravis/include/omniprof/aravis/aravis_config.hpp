// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Acquisition settings of a GenICam camera driven through Aravis. Every field maps
// to a GenICam SFNC feature; what the camera accepted is read back into the same struct.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include "omniprof/core/frame_source.hpp"

namespace omniprof {

enum class TriggerMode : std::uint8_t {
  FreeRun,   ///< TriggerMode=Off, frames at AcquisitionFrameRate
  Software,  ///< TriggerMode=On, TriggerSource=Software; the source fires TriggerSoftware at frame_rate
  Hardware,  ///< TriggerMode=On, TriggerSource=trigger_source (the encoder TTL on Line1)
};

struct AravisConfig {
  std::string device;  ///< device id, serial number or IP address
  std::string pixel_format =
      "Mono8";    ///< Mono8, Mono10, Mono12, Mono16, Mono10Packed, Mono12Packed, Mono10p, Mono12p
  int width = 0;  ///< ROI; 0 keeps the camera's value
  int height = 0;
  std::optional<int> offset_x;  ///< unset keeps the camera's value
  std::optional<int> offset_y;
  std::optional<double> exposure_us;  ///< ExposureTime, microseconds
  std::optional<double> gain;         ///< Gain (camera units, usually dB)
  std::optional<double> frame_rate;   ///< AcquisitionFrameRate (free-run) or software trigger rate, Hz
  TriggerMode trigger = TriggerMode::FreeRun;
  std::string trigger_source = "Line1";           ///< hardware trigger input
  std::string trigger_activation = "RisingEdge";  ///< hardware trigger edge
  std::string strobe_line;    ///< output line driving the laser (LineSource=ExposureActive); empty = none
  int packet_size = 0;        ///< GigE GVSP packet size in bytes; 0 negotiates the largest that works
  int socket_buffer = 0;      ///< GigE receive socket buffer in bytes; 0 sizes it to the payload
  bool packet_resend = true;  ///< ask a GigE camera to resend missing packets
  bool packet_socket = true;  ///< use Aravis's packet socket (needs CAP_NET_RAW); false = plain UDP
  int buffer_count = 16;      ///< frame buffers in the stream's pool
  std::chrono::milliseconds reconnect_min{100};   ///< first back-off after a loss
  std::chrono::milliseconds reconnect_max{2000};  ///< back-off ceiling
  std::optional<std::filesystem::path>
      sensor_file;  ///< sensor.json of the instrument (default: paper design)
};

/// Parses `name` from the string form used in options and config files ("free-run", "software", "hardware").
TriggerMode parse_trigger_mode(const std::string& name);
std::string to_string(TriggerMode mode);

/// Builds a config for `device` from `key=value` options (URI query or config file), for example
/// `pixel_format=Mono12Packed&width=2320&exposure_us=500&trigger=hardware`. Unknown keys and bad
/// values are ConfigErrors naming the key.
AravisConfig aravis_config_from_options(const std::string& device, const SourceOptions& options);

}  // namespace omniprof
