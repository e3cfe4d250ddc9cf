// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "omniprof/core/errors.hpp"
#include "omniprof/io/atomic_file.hpp"
#include "omniprof/io/color_map.hpp"
#include "omniprof/io/rgb_image.hpp"
#include "omniprof/plot/plot.hpp"

using namespace omniprof;
namespace fs = std::filesystem;

namespace {

int count_pixels(const RgbImage& img, Rgb c, int x0 = 0, int x1 = -1, int tolerance = 0, int y1 = -1) {
  if (x1 < 0) x1 = img.width;
  if (y1 < 0) y1 = img.height;
  int n = 0;
  for (int y = 0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const Rgb p = img.at(x, y);
      if (std::abs(p.r - c.r) <= tolerance && std::abs(p.g - c.g) <= tolerance &&
          std::abs(p.b - c.b) <= tolerance) {
        ++n;
      }
    }
  }
  return n;
}

int non_white(const RgbImage& img) { return img.width * img.height - count_pixels(img, {255, 255, 255}); }

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("omniprof_plot_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

// PNG: 8-byte signature, then the IHDR chunk holding width and height big-endian.
std::pair<int, int> png_size(const std::vector<std::uint8_t>& png) {
  const auto be32 = [&](std::size_t at) {
    return (png[at] << 24) | (png[at + 1] << 16) | (png[at + 2] << 8) | png[at + 3];
  };
  return {be32(16), be32(20)};
}

LinePlot sine_plot() {
  LinePlot p;
  p.figure.width = 800;
  p.figure.height = 600;
  p.figure.title = "A sine";
  p.x.title = "angle (deg)";
  p.y.title = "value (1)";
  PlotSeries s;
  for (int i = 0; i <= 36; ++i) {
    s.x.push_back(i * 10.0);
    s.y.push_back(std::sin(i * 10.0 * M_PI / 180.0));
  }
  s.label = "sin";
  s.color = Rgb{255, 0, 0};
  s.marker = Marker::Circle;
  p.series.push_back(s);
  return p;
}

HeatMap ramp_map() {
  HeatMap m;
  m.figure.width = 900;
  m.figure.height = 650;
  m.x.title = "x (m)";
  m.y.title = "y (m)";
  m.color_bar_label = "value (m)";
  for (int i = 0; i < 40; ++i) m.x_centres.push_back(i * 0.25);
  for (int j = 0; j < 30; ++j) m.y_centres.push_back(j * 0.5);
  for (int j = 0; j < 30; ++j) {
    for (int i = 0; i < 40; ++i) {
      m.values.push_back(i < 10 ? std::numeric_limits<double>::quiet_NaN() : m.x_centres[i]);
    }
  }
  m.mask_color = {255, 0, 255};
  m.mask_label = "masked";
  return m;
}

}  // namespace

TEST(NiceTicks, AreRoundAndInside) {
  EXPECT_EQ(nice_ticks(0, 1), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1.0}));
  const auto t = nice_ticks(10, 100);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(nice_step(10, 100), 20);
  for (double v : t) {
    EXPECT_GE(v, 10);
    EXPECT_LE(v, 100);
    EXPECT_NEAR(std::fmod(v, 20.0), 0.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(nice_step(0, 0.047), 0.01);
  EXPECT_DOUBLE_EQ(nice_step(-3e4, 3e4), 1e4);
}

TEST(ColorMap, ViridisEndsAndClamping) {
  const Rgb lo = color_at(ColorMap::Viridis, 0), hi = color_at(ColorMap::Viridis, 1);
  EXPECT_LT(lo.g, 10);  // dark purple
  EXPECT_GT(lo.b, 60);
  EXPECT_GT(hi.r, 240);  // yellow
  EXPECT_GT(hi.g, 220);
  EXPECT_EQ(color_at(ColorMap::Viridis, -5), lo);
  EXPECT_EQ(color_at(ColorMap::Viridis, std::nan("")), lo);
  EXPECT_EQ(color_at(ColorMap::Viridis, 7), hi);
  EXPECT_EQ(color_at(ColorMap::Grey, 1), (Rgb{255, 255, 255}));
}

TEST(LinePlot, DrawsSeriesAxesAndLegend) {
  const RgbImage img = render_line_plot(sine_plot());
  ASSERT_EQ(img.width, 800);
  ASSERT_EQ(img.height, 600);
  EXPECT_EQ(img.pixels.size(), 800u * 600u * 3u);
  EXPECT_GT(count_pixels(img, {255, 0, 0}), 1500);  // the curve, its markers, the legend swatch
  EXPECT_GT(count_pixels(img, {0, 0, 0}), 1000);    // frame, ticks and text
  EXPECT_EQ(img.at(0, 0), (Rgb{255, 255, 255}));
}

TEST(LinePlot, ErrorBarsAndDashesDraw) {
  LinePlot p = sine_plot();
  p.series[0].y_error.assign(p.series[0].y.size(), 0.3);
  p.series[0].line = LineStyle::Dashed;
  const int with_bars = count_pixels(render_line_plot(p), {255, 0, 0});
  p.series[0].y_error.clear();
  EXPECT_GT(with_bars, count_pixels(render_line_plot(p), {255, 0, 0}) + 500);
}

TEST(LinePlot, RejectsBadInput) {
  LinePlot p = sine_plot();
  p.series[0].y.pop_back();
  EXPECT_THROW(render_line_plot(p), ConfigError);
  p = sine_plot();
  p.series[0].y_error = {1.0};
  EXPECT_THROW(render_line_plot(p), ConfigError);
  p = sine_plot();
  p.series.clear();
  EXPECT_THROW(render_line_plot(p), ConfigError);
  p = sine_plot();
  p.series[0].y.assign(p.series[0].y.size(), std::nan(""));
  EXPECT_THROW(render_line_plot(p), ConfigError);  // nothing finite to scale
  p = sine_plot();
  p.figure.width = 60;
  EXPECT_THROW(render_line_plot(p), ConfigError);
  p = sine_plot();
  p.x.min = 5;
  p.x.max = 1;
  EXPECT_THROW(render_line_plot(p), ConfigError);
}

TEST(HeatMap, MasksNaNAndDrawsColourBar) {
  const HeatMap m = ramp_map();
  const RgbImage img = render_heat_map(m);
  ASSERT_EQ(img.width, 900);
  ASSERT_EQ(img.height, 650);
  // The left quarter of the grid is NaN: a block of the mask colour there, none on
  // the right (the legend's patch is below the plot).
  EXPECT_GT(count_pixels(img, m.mask_color, 0, img.width / 3), 30000);
  EXPECT_EQ(count_pixels(img, m.mask_color, img.width / 3, img.width, 0, img.height * 3 / 4), 0);
  EXPECT_GT(count_pixels(img, m.mask_color, 0, img.width, 0, img.height),
            count_pixels(img, m.mask_color, 0, img.width, 0, img.height * 3 / 4));
  // The colour bar is right of the plot: it holds the map's top colour, which the
  // data reaches only at its right edge.
  const Rgb top = color_at(ColorMap::Viridis, 1.0);
  EXPECT_GT(count_pixels(img, top, img.width * 3 / 4, img.width, 2), 300);
  EXPECT_GT(non_white(img), img.width * img.height / 3);
}

TEST(HeatMap, ContourAndMarkAppear) {
  HeatMap m = ramp_map();
  m.mask_color = {225, 225, 225};
  const Rgb contour{255, 0, 0}, mark{0, 255, 0};
  m.contours.push_back({5.0, "x = 5", contour, 3.0});
  m.marks.push_back({7.0, 10.0, "here", Marker::Plus, mark, 11.0});
  const RgbImage img = render_heat_map(m);
  EXPECT_GT(count_pixels(img, contour), 500);  // a vertical line the plot's height
  EXPECT_GT(count_pixels(img, mark), 40);
  m.contours.clear();
  m.marks.clear();
  EXPECT_EQ(count_pixels(render_heat_map(m), contour), 0);
}

TEST(HeatMap, LogScaleAndRejectsBadGrids) {
  HeatMap m = ramp_map();
  m.scale = ColorScale::Log;
  EXPECT_NO_THROW(render_heat_map(m));
  m.values[30 * 40 - 1] = -1;  // ignored for the range, drawn at the bottom colour
  EXPECT_NO_THROW(render_heat_map(m));
  m.value_min = 0.0;
  EXPECT_THROW(render_heat_map(m), ConfigError);
  m = ramp_map();
  m.values.pop_back();
  EXPECT_THROW(render_heat_map(m), ConfigError);
  m = ramp_map();
  std::swap(m.x_centres[3], m.x_centres[4]);
  EXPECT_THROW(render_heat_map(m), ConfigError);
  m = ramp_map();
  m.values.assign(m.values.size(), std::nan(""));
  EXPECT_THROW(render_heat_map(m), ConfigError);
  m.value_min = 0;
  m.value_max = 1;
  EXPECT_NO_THROW(render_heat_map(m));
}

TEST(Png, EncodesAndWritesAtomically) {
  TempDir dir;
  RgbImage img(31, 17, {10, 20, 30});
  img.set(3, 4, {200, 100, 50});
  EXPECT_EQ(img.at(3, 4), (Rgb{200, 100, 50}));
  const auto png = encode_png(img);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png[1], 'P');
  EXPECT_EQ(png_size(png), std::make_pair(31, 17));
  const fs::path out = dir.path / "figure.png";
  write_png(out, img);
  std::ifstream in(out, std::ios::binary);
  const std::vector<std::uint8_t> back((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
  EXPECT_EQ(back, png);
  // Only the target is left behind, no temporary file.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator{}), 1);
}

TEST(Png, BadPathIsIoErrorAndLeavesNothing) {
  TempDir dir;
  const RgbImage img(8, 8);
  EXPECT_THROW(write_png(dir.path / "missing" / "f.png", img), IoError);
  EXPECT_FALSE(fs::exists(dir.path / "missing"));
  RgbImage broken(8, 8);
  broken.pixels.resize(10);
  EXPECT_THROW(write_png(dir.path / "b.png", broken), ConfigError);
  EXPECT_FALSE(fs::exists(dir.path / "b.png"));
  EXPECT_THROW(RgbImage(0, 5), ConfigError);
}
