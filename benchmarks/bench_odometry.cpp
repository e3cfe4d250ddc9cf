// SPDX-License-Identifier: BSD-3-Clause
// The per-sample and per-frame costs of live odometry: decoding a stream,
// pushing into the pose buffer, matching a frame time under the T_s rule.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "omniprof/odometry/pose_buffer.hpp"
#include "omniprof/odometry/pose_stream_decoder.hpp"
#include "omniprof/odometry/pose_wire.hpp"

namespace {

using namespace omniprof;

PoseSample sample(std::int64_t i) {
  PoseSample s;
  s.timestamp_ns = i * 10'000'000;
  s.position = {0.004 * static_cast<double>(i), 0.1, 0.0};
  s.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(1e-4 * static_cast<double>(i), Eigen::Vector3d::UnitZ()));
  return s;
}

// 1000 samples as one TCP stream would carry them, fed in 4 KiB reads.
void decode(benchmark::State& state, PoseWireFormat format) {
  std::string stream;
  for (int i = 0; i < 1000; ++i) {
    if (format == PoseWireFormat::Line) {
      stream += format_pose_line(sample(i));
    } else {
      const auto p = encode_pose_packet(sample(i));
      stream.append(reinterpret_cast<const char*>(p.data()), p.size());
    }
  }
  PoseStreamDecoder decoder(format);
  std::int64_t last = 0;
  const PoseStreamDecoder::Sink sink = [&](const PoseSample& s) { last = s.timestamp_ns; };
  for (auto _ : state) {
    for (std::size_t pos = 0; pos < stream.size(); pos += 4096) {
      decoder.feed(
          std::span<const char>(stream.data() + pos, std::min<std::size_t>(4096, stream.size() - pos)), sink);
    }
    benchmark::DoNotOptimize(last);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(stream.size()));
}
BENCHMARK_CAPTURE(decode, line, PoseWireFormat::Line);
BENCHMARK_CAPTURE(decode, binary, PoseWireFormat::Binary);

void push(benchmark::State& state) {
  PoseBuffer buffer;
  std::int64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(buffer.push(sample(i++)));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(push);

// A full ring (4096 samples): the binary search plus one slerp.
void match(benchmark::State& state) {
  PoseBuffer buffer;
  for (int i = 0; i < 4096; ++i) buffer.push(sample(i));
  std::int64_t t = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(buffer.match(5'000'000 + (t % 4000) * 10'000'000));
    ++t;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(match);

}  // namespace
