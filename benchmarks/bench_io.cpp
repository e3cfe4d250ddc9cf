// SPDX-License-Identifier: BSD-3-Clause
// Recording and export throughput: the raw frame container (direct I/O where the file
// system takes it) and the point-cloud writers. Files go to $TMPDIR (default /tmp).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <vector>

#include "omniprof/io/cloud_writer.hpp"
#include "omniprof/io/raw_frames.hpp"

namespace fs = std::filesystem;
using namespace omniprof;

namespace {

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("omniprof-bench-" + std::to_string(::getpid()) + "-" + name);
}

// Full-resolution 8-bit frames (2320 x 1728). Arg 1: page-aligned pixels, as the Aravis
// driver's stream buffers are (written straight from memory with O_DIRECT); arg 0: an
// ordinary heap vector, copied once into the writer's aligned staging buffer. The file is
// restarted every 256 frames (1 GB).
void BM_RawContainerWrite(benchmark::State& state) {
  const int w = 2320, h = 1728;
  const std::size_t size = static_cast<std::size_t>(w) * h;
  std::vector<std::uint8_t> heap(size + 1);
  const AlignedBytes page = allocate_aligned(size);
  // The heap copy starts one byte in, so it is never aligned by chance.
  std::uint8_t* pixels = state.range(0) == 1 ? page.get() : heap.data() + 1;
  for (std::size_t i = 0; i < size; ++i) pixels[i] = static_cast<std::uint8_t>(i * 31);
  const FrameView view{pixels, w, h, w, PixelFormat::Mono8, 8};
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
  state.counters["direct"] = writer->direct() ? 1 : 0;
  writer.reset();
  fs::remove(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * w * h);
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawContainerWrite)
    ->ArgName("aligned")
    ->Arg(0)
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Batches of one frame's worth of points (2048 rays), like the process pipeline.
void cloud_write(benchmark::State& state, const char* name) {
  std::vector<CloudPoint> batch(2048);
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const auto f = static_cast<float>(i);
    batch[i] = {1.234567f + f * 1e-3f,
                -2.5f + f * 1e-4f,
                0.75f - f * 1e-5f,
                120.0f,
                static_cast<std::int32_t>(i),
                7,
                1e-4f};
  }
  const fs::path path = scratch(name);
  for (auto _ : state) {
    auto writer = open_cloud_writer(path);
    for (int k = 0; k < 500; ++k) writer->write(batch);  // 1 M points a file
    writer->commit();
  }
  fs::remove(path);
  state.counters["points_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 500 * 2048, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(cloud_write, ply, "cloud.ply")->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cloud_write, obj, "cloud.obj")->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(cloud_write, pcd, "cloud.pcd")->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
