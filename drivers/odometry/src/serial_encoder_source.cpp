// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/odometry/serial_encoder_source.hpp"

#include <charconv>
#include <cmath>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

std::optional<std::int64_t> integer(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

std::optional<EncoderReading> parse_encoder_line(std::string_view line) {
  const auto comma = line.find(',');
  if (comma == std::string_view::npos) {
    const auto ticks = integer(line);
    if (!ticks) return std::nullopt;
    return EncoderReading{std::nullopt, *ticks};
  }
  const auto t = integer(line.substr(0, comma));
  const auto ticks = integer(line.substr(comma + 1));
  if (!t || !ticks) return std::nullopt;
  return EncoderReading{*t, *ticks};
}

SerialEncoderSource::SerialEncoderSource(SerialEncoderConfig encoder, OdometryConfig config)
    : OdometrySource(config), encoder_(std::move(encoder)) {
  if (!std::isfinite(encoder_.mm_per_tick) || encoder_.mm_per_tick == 0.0) {
    throw ConfigError("mm_per_tick", "the encoder calibration must be a finite, non-zero length per tick");
  }
  if (!encoder_.axis.allFinite() || std::abs(encoder_.axis.norm() - 1.0) > 1e-6) {
    throw ConfigError("axis", "the track direction must be a unit vector");
  }
  thread_ = std::thread([this] { run(); });
}

SerialEncoderSource::~SerialEncoderSource() {
  stop_.store(true);
  thread_.join();
}

std::string SerialEncoderSource::describe() const { return "serial:" + encoder_.line.path; }

std::optional<std::int64_t> SerialEncoderSource::latest_ticks() const {
  if (!have_ticks_.load()) return std::nullopt;
  return latest_ticks_.load();
}

PoseSample SerialEncoderSource::pose_for(std::int64_t ticks, std::int64_t timestamp_ns) const {
  PoseSample s;
  s.timestamp_ns = timestamp_ns;
  s.position = encoder_.origin + encoder_.axis * (static_cast<double>(ticks) * encoder_.mm_per_tick * 1e-3);
  return s;
}

double SerialEncoderSource::ticks_at(const Eigen::Vector3d& position) const {
  return encoder_.axis.dot(position - encoder_.origin) / encoder_.axis.squaredNorm() /
         (encoder_.mm_per_tick * 1e-3);
}

void SerialEncoderSource::run() {
  std::chrono::milliseconds backoff = config().backoff_min;
  const auto poll = std::chrono::milliseconds(100);  // how often stop_ is looked at
  DecoderCounters counters;                          // cumulative across reconnections
  while (!stop_.load()) {
    try {
      SerialLine line(encoder_.line);
      set_connected(true);
      backoff = config().backoff_min;
      while (!stop_.load()) {
        const LineResult r = line.read_line(poll);
        if (r.status == LineStatus::Timeout) continue;
        if (r.status == LineStatus::Oversized) {
          ++counters.oversized;
        } else if (const auto reading = parse_encoder_line(r.text)) {
          const std::int64_t now = monotonic_now_ns();
          latest_ticks_.store(reading->ticks);
          have_ticks_.store(true);
          ingest(pose_for(reading->ticks, reading->timestamp_ns.value_or(now)), now);
          ++counters.samples;
        } else {
          ++counters.malformed;
        }
        set_decoder_counters(counters);
      }
    } catch (const Error& e) {
      set_connected(false, e.what());
      // Sleep the back-off in poll-sized steps so destruction stays prompt.
      for (auto waited = std::chrono::milliseconds(0); waited < backoff && !stop_.load(); waited += poll) {
        std::this_thread::sleep_for(poll);
      }
      backoff = std::min(backoff * 2, config().backoff_max);
    }
  }
}

}  // namespace omniprof
