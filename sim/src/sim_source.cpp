#include "omniprof/sim/sim_source.hpp"

#include <cmath>
#include <set>
#include <thread>

#include "omniprof/core/errors.hpp"

namespace omniprof {
namespace {

double option_number(const SourceOptions& options, const std::string& key, double fallback) {
  const auto it = options.find(key);
  if (it == options.end()) return fallback;
  try {
    std::size_t used = 0;
    const double value = std::stod(it->second, &used);
    if (used != it->second.size() || !std::isfinite(value)) throw std::invalid_argument(key);
    return value;
  } catch (const std::exception&) {
    throw ConfigError(key, "expected a number, got '" + it->second + "'");
  }
}

int option_integer(const SourceOptions& options, const std::string& key, int fallback) {
  const double value = option_number(options, key, fallback);
  if (value != std::floor(value) || value < 0 || value > 1e9) {
    throw ConfigError(key, "expected a non-negative integer");
  }
  return static_cast<int>(value);
}

}  // namespace

SimulationConfig simulation_config_from_options(const std::string& scene, const SourceOptions& options) {
  static const std::set<std::string> known{"frames", "seed", "config", "bit_depth", "read_noise",
                                           "line_sigma", "line_peak", "rate", "buffers"};
  for (const auto& [key, value] : options) {
    if (known.count(key) == 0) {
      throw ConfigError(key, "unknown sim: option (known: frames, seed, config, bit_depth, read_noise, line_sigma, "
                             "line_peak, rate, buffers)");
    }
  }
  SimulationConfig c = default_simulation_config(scene);
  if (const auto it = options.find("config"); it != options.end()) c = load_simulation_config(scene, it->second);
  c.frames = option_integer(options, "frames", c.frames);
  c.seed = static_cast<std::uint64_t>(option_integer(options, "seed", static_cast<int>(c.seed)));
  c.render.bit_depth = option_integer(options, "bit_depth", c.render.bit_depth);
  c.render.read_noise = option_number(options, "read_noise", c.render.read_noise);
  c.render.line_sigma = option_number(options, "line_sigma", c.render.line_sigma);
  c.render.line_peak = option_number(options, "line_peak", c.render.line_peak);
  validate(c);
  return c;
}

SimSource::SimSource(SimulationConfig config, SimSourceOptions options)
    : sensor_(std::move(config)), options_(options) {
  if (!(options_.rate >= 0) || !std::isfinite(options_.rate)) throw ConfigError("rate", "must be >= 0 frames/s");
  if (options_.buffers < 1 || options_.buffers > 64) throw ConfigError("buffers", "must be between 1 and 64");
  const std::size_t stride = static_cast<std::size_t>(sensor_.sensor().camera.width) * (sensor_.bit_depth() == 8 ? 1U : 2U);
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
      const auto due = start_time_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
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
    if (!freed_.wait_until(lock, deadline, [this] { return !free_.empty(); })) return {FetchStatus::Timeout, {}};
    buffer = free_.back();
    free_.pop_back();
    index = next_++;
  }
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(sensor_.sensor().camera.width) * (sensor_.bit_depth() == 8 ? 1 : 2);
  FrameView view;
  try {
    view = sensor_.render(index, buffer, stride);
  } catch (...) {
    release(buffer);
    throw;
  }
  FrameInfo info = sensor_.frame_info(index);
  info.host_timestamp_ns = monotonic_now_ns();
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
  static const bool once = register_source_scheme("sim", [](const std::string& rest, const SourceOptions& options) {
    const SimulationConfig config = simulation_config_from_options(rest, options);
    SimSourceOptions o;
    o.rate = option_number(options, "rate", 0.0);
    o.buffers = option_integer(options, "buffers", o.buffers);
    return std::unique_ptr<FrameSource>(std::make_unique<SimSource>(config, o));
  });
  (void)once;
}

}  // namespace omniprof
