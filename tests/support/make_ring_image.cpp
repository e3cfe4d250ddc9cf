// SPDX-License-Identifier: BSD-3-Clause
// Writes a synthetic frame with a laser ring for the CLI tests:
//   make_ring_image OUT.(pgm|png|tiff) WIDTH HEIGHT RADIUS BIT_DEPTH
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "synthetic_frame.hpp"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: make_ring_image OUT WIDTH HEIGHT RADIUS BIT_DEPTH\n");
    return 2;
  }
  omniprof::test::SyntheticFrameSpec spec;
  spec.width = std::atoi(argv[2]);
  spec.height = std::atoi(argv[3]);
  spec.cx = (spec.width - 1) / 2.0;
  spec.cy = (spec.height - 1) / 2.0;
  spec.bit_depth = std::atoi(argv[5]);
  spec.scale = spec.bit_depth == 8 ? 1.0 : 16.0;
  const double radius = std::atof(argv[4]);
  const omniprof::test::RingLine line = omniprof::test::wavy_ring(radius, 2.0);
  // A saturated stretch of the same line, so the overlay shows both colours.
  const auto stretch = [wavy = line.radius](double phi) {
    return phi > 1.2 && phi < 1.9 ? wavy(phi) : -100.0;
  };
  spec.lines = {line, {stretch, 2.0, 400.0}};
  const omniprof::Frame frame = omniprof::test::render_synthetic(spec);
  const auto& v = frame.view();
  const cv::Mat image(v.height, v.width, spec.bit_depth == 8 ? CV_8UC1 : CV_16UC1,
                      const_cast<std::uint8_t*>(v.data), static_cast<std::size_t>(v.stride));
  return cv::imwrite(argv[1], image) ? 0 : 1;
}
