// SPDX-License-Identifier: BSD-3-Clause
// Virtual-sensor rendering: full 2320 x 1728 frames of the default scenes.
#include <benchmark/benchmark.h>

#include <vector>

#include "omniprof/sim/virtual_sensor.hpp"

using namespace omniprof;

namespace {

void render_scene(benchmark::State& state, const char* scene, int bit_depth) {
  SimulationConfig config = default_simulation_config(scene);
  config.render.bit_depth = bit_depth;
  VirtualSensor sensor(config);
  std::vector<std::uint8_t> buffer(sensor.frame_bytes());
  const std::ptrdiff_t stride = sensor.sensor().camera.width * (bit_depth == 8 ? 1 : 2);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sensor.render(k, buffer.data(), stride));
    k = (k + 1) % sensor.frame_count();
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderCorridor(benchmark::State& state) { render_scene(state, "corridor", 8); }
void BM_RenderCorridor16(benchmark::State& state) { render_scene(state, "corridor", 16); }
void BM_RenderBoard(benchmark::State& state) { render_scene(state, "board", 8); }
void BM_RenderMirror(benchmark::State& state) { render_scene(state, "mirror", 8); }

// The exact truth of all 2048 rays of a corridor frame (trace plus one cast a ray).
void BM_CorridorRayTruth(benchmark::State& state) {
  VirtualSensor sensor(default_simulation_config("corridor"));
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sensor.ray_truth(k));
    k = (k + 1) % sensor.frame_count();
  }
}

}  // namespace

BENCHMARK(BM_RenderCorridor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderCorridor16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderBoard)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderMirror)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CorridorRayTruth)->Unit(benchmark::kMillisecond);
