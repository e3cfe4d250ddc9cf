// Recording and export throughput: the raw frame container (to the page cache)
// and the point-cloud writers. Files go to $TMPDIR (default /tmp).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "omniprof/cloud_writer.hpp"
#include "omniprof/raw_frames.hpp"

namespace fs = std::filesystem;
using namespace omniprof;

namespace {

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("omniprof-bench-" + std::to_string(::getpid()) + "-" + name);
}

// Full-resolution 8-bit frames (2320 x 1728) as the camera delivers them; the
// file is restarted every 256 frames (1 GB) so the page cache is not exhausted.
void BM_RawContainerWrite(benchmark::State& state) {
  const int w = 2320, h = 1728;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint8_t>(i * 31);
  const FrameView view{pixels.data(), w, h, w, PixelFormat::Mono8, 8};
  const fs::path path = scratch("frames.raw");
  auto writer = std::make_unique<RawFrameWriter>(path);
  FrameInfo info;
  for (auto _ : state) {
    if (writer->frames() == 256) {
      state.PauseTiming();
      writer = std::make_unique<RawFrameWriter>(path);
      state.ResumeTiming();
    }
    writer->write(view, info);
    ++info.index;
  }
  writer.reset();
  fs::remove(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * w * h);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawContainerWrite)->UseRealTime()->Unit(benchmark::kMillisecond);

// Batches of one frame's worth of points (2048 rays), like the process pipeline.
void cloud_write(benchmark::State& state, const char* name) {
  std::vector<CloudPoint> batch(2048);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto f = static_cast<float>(i);
    batch[i] = {1.234567f + f * 1e-3f, -2.5f + f * 1e-4f, 0.75f - f * 1e-5f, 120.0f, static_cast<std::int32_t>(i), 7,
                1e-4f};
  }
  const fs::path path = scratch(name);
  for (auto _ : state) {
    auto writer = open_cloud_writer(path);
    for (int k = 0; k < 500; ++k) writer->write(batch);  // 1 M points a file
    writer->commit();
  }
  fs::remove(path);
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * 500 * 2048,
                                                      benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(cloud_write, ply, "cloud.ply")->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cloud_write, obj, "cloud.obj")->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cloud_write, pcd, "cloud.pcd")->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
