// SPDX-License-Identifier: BSD-3-Clause
// Radial peak extraction on a full camera frame (2320 x 1728 Mono8, a 270-degree line):
// (a) one plain read pass (the memory floor), (b) the OpenCV way done well, (c) the
// Extractor on one thread (and on a frame lit everywhere), (d) batches on a thread pool,
// (e) the virtual sensor's corridor frame clean and under the field conditions (lamps, a
// secondary reflection, glints, speckle, blur, defects), ours against the OpenCV way.
// Prints the ratios at the end.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <opencv2/core.hpp>
#include <string>

#include "extract_baselines.hpp"
#include "omniprof/core/extract_batch.hpp"
#include "omniprof/core/extractor.hpp"
#include "omniprof/sim/virtual_sensor.hpp"
#include "synthetic_frame.hpp"

using namespace omniprof;

namespace {

struct Scene {
  SensorConfig sensor = default_sensor_config(2320, 1728);
  test::RingLine line;  // the truth of the frames
  std::vector<Frame> frames;
  Frame lit;  // lit everywhere: the diagonal ramp of Aravis's fake camera, no line

  Scene() {
    const int w = sensor.camera.width, h = sensor.camera.height;
    std::vector<std::uint8_t> ramp(static_cast<std::size_t>(w) * h);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u)
        ramp[static_cast<std::size_t>(v) * w + u] = static_cast<std::uint8_t>((u + v) % 256);
    }
    lit = Frame(std::move(ramp), FrameView{nullptr, w, h, w, PixelFormat::Mono8, 8}, {});
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      const test::SyntheticFrameSpec spec = test::benchmark_ring(sensor.camera.width, sensor.camera.height,
                                                                 sensor.center.x(), sensor.center.y(), seed);
      line = spec.lines[0];
      frames.push_back(test::render_synthetic(spec));
    }
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

// Frame 47 of the corridor drive: a lamp crosses the line, the reflection spans 80 degrees.
struct CorridorFrame {
  SensorConfig sensor;
  std::vector<std::uint8_t> pixels;
  FrameView view;

  explicit CorridorFrame(const std::string& conditions) {
    SimulationConfig c = default_simulation_config("corridor");
    apply_conditions_preset(c, conditions);
    VirtualSensor sim(c);
    sensor = sim.sensor();
    pixels.resize(sim.frame_bytes());
    view = sim.render(47, pixels.data(), sensor.camera.width);
  }
};

const CorridorFrame& corridor(bool field) {
  static const CorridorFrame clean("clean");
  static const CorridorFrame rough("field");
  return field ? rough : clean;
}

void BM_ExtractorCorridor(benchmark::State& state) {
  const CorridorFrame& f = corridor(state.range(0) != 0);
  ExtractorOptions options;
  options.selection = PeakSelection::Continuity;
  const Extractor ex(f.sensor, options);
  Profile out;
  for (auto _ : state) {
    ex.extract(f.view, {}, out);
    benchmark::DoNotOptimize(out.peaks.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["peaks"] = static_cast<double>(out.peaks.size());
}

void BM_OpenCvRemapCorridor(benchmark::State& state) {
  const CorridorFrame& f = corridor(state.range(0) != 0);
  RemapExtractor remap(f.sensor);
  Profile out;
  for (auto _ : state) {
    remap.extract(f.view, out);
    benchmark::DoNotOptimize(out.peaks.data());
  }
  state.SetItemsProcessed(state.iterations());
}

double mean_abs_error(const Profile& p) {
  double sum = 0;
  for (const Peak& k : p.peaks)
    sum += std::abs(k.radius - scene().line.radius(2 * std::numbers::pi * k.ray / p.rays_total));
  return p.peaks.empty() ? 0.0 : sum / p.peaks.size();
}

void BM_MemoryFloor(benchmark::State& state) {
  const FrameView view = scene().frames[0].view();
  for (auto _ : state) benchmark::DoNotOptimize(read_pass(view));
  state.SetItemsProcessed(state.iterations());
}

void BM_OpenCvRemap(benchmark::State& state) {
  RemapExtractor remap(scene().sensor);
  Profile out;
  const FrameView view = scene().frames[0].view();
  for (auto _ : state) {
    remap.extract(view, out);
    benchmark::DoNotOptimize(out.peaks.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["peaks"] = static_cast<double>(out.peaks.size());
  state.counters["mean_abs_err_px"] = mean_abs_error(out);
}

void BM_Extractor(benchmark::State& state) {
  const Extractor ex(scene().sensor);
  Profile out;
  const FrameView view = scene().frames[0].view();
  for (auto _ : state) {
    ex.extract(view, {}, out);
    benchmark::DoNotOptimize(out.peaks.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["peaks"] = static_cast<double>(out.peaks.size());
  state.counters["mean_abs_err_px"] = mean_abs_error(out);
}

// The worst case for extraction: above the threshold nearly everywhere, every ray sampled whole.
void BM_ExtractorLitWidely(benchmark::State& state) {
  const Extractor ex(scene().sensor);
  Profile out;
  const FrameView view = scene().lit.view();
  for (auto _ : state) {
    ex.extract(view, {}, out);
    benchmark::DoNotOptimize(out.peaks.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["peaks"] = static_cast<double>(out.peaks.size());
}

void BM_ExtractBatch(benchmark::State& state) {
  const Extractor ex(scene().sensor);
  ThreadPool pool(static_cast<int>(state.range(0)));
  std::vector<FrameView> views;
  for (int k = 0; k < 16; ++k) views.push_back(scene().frames[static_cast<std::size_t>(k) % 4].view());
  std::vector<Profile> out(views.size());
  for (auto _ : state) {
    extract_batch(ex, views, {}, out, pool);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(views.size()));
}

BENCHMARK(BM_MemoryFloor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvRemap)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Extractor)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExtractorLitWidely)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExtractorCorridor)->ArgName("field")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvRemapCorridor)->ArgName("field")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExtractBatch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Collects frames per second by benchmark name (the best repetition) to print the ratios
// after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const auto it = run.counters.find("items_per_second");
      if (it == run.counters.end() || run.run_type != Run::RT_Iteration) continue;
      // The fastest of the repetitions: a busy host only ever adds time.
      const auto [at, fresh] = fps_.try_emplace(run.benchmark_name(), it->second);
      if (!fresh && it->second.value > at->second.value) at->second = it->second;
    }
  }
  void print_ratios() const {
    const auto get = [&](const std::string& name) {
      const auto it = fps_.find(name);
      return it == fps_.end() ? 0.0 : it->second.value;
    };
    const double ours = get("BM_Extractor");
    if (ours <= 0) return;
    std::printf("\nframes per second: ours %.0f, OpenCV way %.0f, memory floor %.0f\n", ours,
                get("BM_OpenCvRemap"), get("BM_MemoryFloor"));
    if (get("BM_OpenCvRemap") > 0)
      std::printf("ours / OpenCV way: %.2fx faster\n", ours / get("BM_OpenCvRemap"));
    if (get("BM_MemoryFloor") > 0)
      std::printf("ours / memory floor: %.2fx the time of one read pass\n", get("BM_MemoryFloor") / ours);
    const double t1 = get("BM_ExtractBatch/1/real_time");
    const double t2 = get("BM_ExtractBatch/2/real_time");
    if (t1 > 0 && t2 > 0)
      std::printf("batch: 1 thread %.0f fps, 2 threads %.0f fps (%.2fx)\n", t1, t2, t2 / t1);
    const double clean = get("BM_ExtractorCorridor/field:0");
    const double field = get("BM_ExtractorCorridor/field:1");
    const double cv_field = get("BM_OpenCvRemapCorridor/field:1");
    if (clean > 0 && field > 0 && cv_field > 0) {
      std::printf(
          "corridor: clean %.0f fps, field %.0f fps (%.2fx the time), OpenCV way on field %.0f fps (ours "
          "%.2fx faster)\n",
          clean, field, clean / field, cv_field, field / cv_field);
    }
  }

 private:
  std::map<std::string, benchmark::Counter> fps_;
};

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // single-thread comparison: OpenCV would otherwise parallelise remap
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
