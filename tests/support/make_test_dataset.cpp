// SPDX-License-Identifier: BSD-3-Clause
// Writes a small ring dataset for the CLI tests:
//   make_test_dataset DIR [--frames N] [--format png|pgm|tiff|raw] [--bit-depth B] [--odometry FIRST LAST]
#include <cstdlib>
#include <iostream>
#include <string>

#include "omniprof/core/errors.hpp"
#include "ring_dataset.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr
        << "usage: make_test_dataset DIR [--frames N] [--format F] [--bit-depth B] [--odometry FIRST LAST]\n";
    return 2;
  }
  omniprof::test::RingDatasetSpec spec;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&] {
      if (i + 1 >= argc) {
        std::cerr << arg << " needs a value\n";
        std::exit(2);
      }
      return std::string(argv[++i]);
    };
    if (arg == "--frames") {
      spec.frames = std::stoi(value());
    } else if (arg == "--format") {
      spec.format = omniprof::parse_image_format(value());
    } else if (arg == "--bit-depth") {
      spec.bit_depth = std::stoi(value());
    } else if (arg == "--odometry") {
      spec.odometry_first = std::stoi(value());
      spec.odometry_last = std::stoi(value());
    } else {
      std::cerr << "unknown option " << arg << '\n';
      return 2;
    }
  }
  try {
    omniprof::test::write_ring_dataset(argv[1], spec);
  } catch (const omniprof::Error& e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
  return 0;
}
