// SPDX-License-Identifier: BSD-3-Clause
// Plot labels are UTF-8 drawn with a TrueType font: µ, ρ and φ come out as their own glyphs
// (Hershey text drew '?' for each), sitting on the same baseline as ASCII.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <string>

#include "plot_canvas.hpp"

namespace omniprof::plot_detail {
namespace {

constexpr int kTop = 10;
const TextStyle kStyle{24, 1};

// The text drawn black on white, its cap top at row kTop: returns the ink mask.
cv::Mat ink(const std::string& text) {
  cv::Mat img(80, 240, CV_8UC3, cv::Scalar(255, 255, 255));
  put_text(img, text, {10, kTop}, kStyle, cv::Scalar(0, 0, 0));
  cv::Mat grey;
  cv::extractChannel(img, grey, 0);
  return grey < 128;
}

int rows_with_ink_from(const cv::Mat& mask, int row) {
  int n = 0;
  for (int y = row; y < mask.rows; ++y) n += cv::countNonZero(mask.row(y)) > 0 ? 1 : 0;
  return n;
}

TEST(PlotText, MicroIsItsOwnGlyphWithADescender) {
  const cv::Mat mu = ink("µ");
  const cv::Mat u = ink("u");
  ASSERT_GT(cv::countNonZero(mu), 20);
  ASSERT_GT(cv::countNonZero(u), 20);
  const int baseline = kTop + static_cast<int>(kStyle.px);
  // µ's tail reaches below the baseline; u stays above it.
  EXPECT_GE(rows_with_ink_from(mu, baseline + 2), 3);
  EXPECT_EQ(rows_with_ink_from(u, baseline + 2), 0);
}

TEST(PlotText, GreekLettersDifferFromEachOtherAndFromAQuestionMark) {
  const cv::Mat rho = ink("ρ"), phi = ink("φ"), question = ink("?");
  EXPECT_GT(cv::countNonZero(rho), 20);
  EXPECT_GT(cv::countNonZero(phi), 20);
  EXPECT_GT(cv::countNonZero(rho != phi), 20);
  EXPECT_GT(cv::countNonZero(rho != question), 20);
}

TEST(PlotText, SizeCountsCharactersNotBytes) {
  // "µm" is three bytes of UTF-8 but two glyphs: as wide as two letters, not three.
  const int two = text_size("um", kStyle).width;
  EXPECT_NEAR(text_size("µm", kStyle).width, two, two / 4);
  EXPECT_EQ(text_size("µm", kStyle).height, static_cast<int>(kStyle.px));
}

}  // namespace
}  // namespace omniprof::plot_detail
