// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/sim/sim_source.hpp"

#include <cmath>
#include <thread>

#include "config_reader.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

const std::vector<std::string_view> kSimOptions = {"frames",    "seed",       "config",      "conditions",
                                                   "bit_depth", "read_noise", "line_sigma",  "line_peak",
                                                   "rate",      "buffers",    "exposure_us", "gain_db"};

}  // namespace

SimulationConfig simulation_config_from_options(const std::string& scene, const SourceOptions& options) {
  const nlohmann::json doc = ConfigNode::options_document(options);
  const ConfigNode o(doc, "", ConfigNode::Scalars::Text);
  o.expect_keys(kSimOptions, "sim: option");
  // The preset first: the scene file and the other options override single values of it.
  SimulationConfig c = default_simulation_config(scene);
  if (const auto conditions = o.find("conditions")) apply_conditions_preset(c, conditions->string());
  if (const auto config = o.find("config")) apply_simulation_file(c, config->string());
  o.read("frames", c.frames);
  o.read("seed", c.seed);
  o.read("bit_depth", c.render.bit_depth);
  o.read("read_noise", c.render.read_noise);
  o.read("line_sigma", c.render.line_sigma);
  o.read("line_peak", c.render.line_peak);
  validate(c);
  return c;
}

SimSource::SimSource(SimulationConfig config, SimSourceOptions options)
    : sensor_(std::move(config)), odometry_(sensor_.odometry()), options_(options) {
  if (!(options_.rate >= 0) || !std::isfinite(options_.rate))
    throw ConfigError("rate", "must be >= 0 frames/s");
  if (options_.buffers < 1 || options_.buffers > 64) throw ConfigError("buffers", "must be between 1 and 64");
  if (options_.exposure.exposure_us < 0) throw ConfigError("exposure_us", "must be >= 0 microseconds");
  if (options_.exposure.exposure_us > 0) sensor_.set_exposure(options_.exposure);
  const std::size_t stride =
      static_cast<std::size_t>(sensor_.sensor().camera.width) * (sensor_.bit_depth() == 8 ? 1U : 2U);
  buffers_.resize(static_cast<std::size_t>(options_.buffers));
  for (auto& b : buffers_) {
    b.resize(stride * static_cast<std::size_t>(sensor_.sensor().camera.height));
    free_.push_back(b.data());
  }
}

SimSource::~SimSource() = default;

void SimSource::start() {
  const std::lock_guard lock(mutex_);
  if (started_) return;
  started_ = true;
  // Pacing resumes where it stopped: frame next_ is due now.
  start_time_ = std::chrono::steady_clock::now() -
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(
                    options_.rate > 0 ? static_cast<double>(next_) / options_.rate : 0.0));
}

void SimSource::stop() noexcept {
  const std::lock_guard lock(mutex_);
  started_ = false;
}

void SimSource::release(void* buffer) noexcept {
  {
    const std::lock_guard lock(mutex_);
    free_.push_back(static_cast<std::uint8_t*>(buffer));
  }
  freed_.notify_one();
}

FetchResult SimSource::next(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint8_t* buffer = nullptr;
  std::size_t index = 0;
  {
    std::unique_lock lock(mutex_);
    if (next_ >= sensor_.frame_count()) return {FetchStatus::EndOfStream, {}};
    if (!started_) {
      // Like a camera that is not acquiring: nothing arrives.
      lock.unlock();
      std::this_thread::sleep_until(deadline);
      return {FetchStatus::Timeout, {}};
    }
    if (options_.rate > 0) {
      const auto due =
          start_time_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(static_cast<double>(next_) / options_.rate));
      if (due > deadline) {
        lock.unlock();
        std::this_thread::sleep_until(deadline);
        return {FetchStatus::Timeout, {}};
      }
      lock.unlock();
      std::this_thread::sleep_until(due);
      lock.lock();
    }
    if (!freed_.wait_until(lock, deadline, [this] { return !free_.empty(); }))
      return {FetchStatus::Timeout, {}};
    buffer = free_.back();
    free_.pop_back();
    index = next_++;
  }
  const std::ptrdiff_t stride =
      static_cast<std::ptrdiff_t>(sensor_.sensor().camera.width) * (sensor_.bit_depth() == 8 ? 1 : 2);
  FrameView view;
  try {
    view = sensor_.render(index, buffer, stride);
  } catch (...) {
    release(buffer);
    throw;
  }
  FrameInfo info = sensor_.frame_info(index);
  info.host_timestamp_ns = monotonic_now_ns();
  info.exposure_us = sensor_.exposure().exposure_us;
  info.gain_db = sensor_.exposure().gain_db;
  {
    const std::lock_guard lock(mutex_);
    ++counters_.completed;
  }
  return {FetchStatus::Frame, Frame(view, info, this, buffer)};
}

SourceCounters SimSource::counters() const {
  const std::lock_guard lock(mutex_);
  return counters_;
}

std::string SimSource::describe() const { return "sim:" + sensor_.config().scene; }

void register_sim_source() {
  static const bool once =
      register_source_scheme("sim", [](const std::string& rest, const SourceOptions& options) {
        const SimulationConfig config = simulation_config_from_options(rest, options);  // checks every key
        const nlohmann::json doc = ConfigNode::options_document(options);
        const ConfigNode o(doc, "", ConfigNode::Scalars::Text);
        SimSourceOptions so;
        o.read("rate", so.rate);
        o.read("buffers", so.buffers);
        o.read("exposure_us", so.exposure.exposure_us);
        o.read("gain_db", so.exposure.gain_db);
        return std::unique_ptr<FrameSource>(std::make_unique<SimSource>(config, so));
      });
  (void)once;
}

}  // namespace omniprof
