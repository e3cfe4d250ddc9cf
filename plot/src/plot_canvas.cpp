// SPDX-License-Identifier: BSD-3-Clause
#include "plot_canvas.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

#include "omniprof/core/errors.hpp"

namespace omniprof::plot_detail {
namespace {

// Labels carry Unicode (µm, ρ, φ), which the Hershey fonts cannot draw: TrueType through
// OpenCV's freetype module, from the Debian package fonts-dejavu-core.
constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr double kCapHeightEm = 0.729;  // DejaVu Sans cap height, in em
constexpr int kShift = 4;               // sub-pixel bits for cv drawing
constexpr double kSub = 1 << kShift;
const cv::Scalar kBlack{0, 0, 0};
const cv::Scalar kGridGrey{228, 228, 228};

// The em size in pixels that gives the style's cap height.
int font_height(const TextStyle& s) {
  return std::max(1, static_cast<int>(std::lround(s.px / kCapHeightEm)));
}

// FreeType2 is not thread-safe: one loaded face per drawing thread.
cv::freetype::FreeType2& font() {
  thread_local const cv::Ptr<cv::freetype::FreeType2> face = [] {
    if (!std::filesystem::exists(kFontPath)) {
      throw IoError(
          fmt::format("the plot font {} is missing: install the Debian package fonts-dejavu-core "
                      "(scripts/install-deps.sh)",
                      kFontPath));
    }
    cv::Ptr<cv::freetype::FreeType2> f = cv::freetype::createFreeType2();
    f->loadFontData(kFontPath, 0);
    return f;
  }();
  return *face;
}

// Draws UTF-8 `text` with its baseline starting at `origin`.
void draw_text(cv::Mat& img, const std::string& text, cv::Point origin, const TextStyle& style,
               const cv::Scalar& color) {
  font().putText(img, text, origin, font_height(style), color, cv::FILLED, cv::LINE_AA, true);
}

cv::Point sub(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x * kSub)), static_cast<int>(std::lround(p.y * kSub))};
}

int thick(double width) { return std::max(1, static_cast<int>(std::lround(width))); }

constexpr int kTickLength = 7;

}  // namespace

RgbImage to_rgb_image(const cv::Mat& bgr_image) {
  RgbImage out(bgr_image.cols, bgr_image.rows);
  cv::Mat rgb(bgr_image.rows, bgr_image.cols, CV_8UC3, out.pixels.data());
  cv::cvtColor(bgr_image, rgb, cv::COLOR_BGR2RGB);
  return out;
}

Fonts fonts_for(const FigureStyle& style) {
  // Text grows with the figure so that a figure shown at a page width stays legible.
  const double size = std::sqrt(static_cast<double>(style.width) * style.height) / 926.0;
  const double s = style.font_scale * std::clamp(size, 0.6, 2.5);
  const auto make = [s](double px) {
    TextStyle t;
    t.px = px * s;
    t.thickness = t.px >= 19.5 ? 2 : 1;
    return t;
  };
  Fonts f;
  f.tick = make(16);
  f.label = make(19);
  f.title = make(21);
  f.legend = make(16);
  f.pad = std::max(4, static_cast<int>(std::lround(8 * s)));
  return f;
}

cv::Size text_size(const std::string& text, const TextStyle& style) {
  int baseline = 0;
  const cv::Size s = font().getTextSize(text, font_height(style), cv::FILLED, &baseline);
  // The height is the cap height whatever the letters, so that labels align on one line.
  return {s.width, static_cast<int>(std::lround(style.px))};
}

void put_text(cv::Mat& img, const std::string& text, cv::Point anchor, const TextStyle& style,
              const cv::Scalar& color, HAlign h, VAlign v) {
  const cv::Size s = text_size(text, style);
  cv::Point origin = anchor;
  if (h == HAlign::Center) origin.x -= s.width / 2;
  if (h == HAlign::Right) origin.x -= s.width;
  if (v == VAlign::Top) origin.y += s.height;
  if (v == VAlign::Middle) origin.y += s.height / 2;
  draw_text(img, text, origin, style, color);
}

void put_text_vertical(cv::Mat& img, const std::string& text, cv::Point centre, const TextStyle& style,
                       const cv::Scalar& color) {
  const cv::Size s = text_size(text, style);
  const int descent = static_cast<int>(std::ceil(0.3 * font_height(style)));  // below the baseline
  const int margin = 3;
  cv::Mat canvas = cv::Mat::zeros(s.height + descent + 2 * margin, s.width + 2 * margin, CV_8UC3);
  draw_text(canvas, text, {margin, margin + s.height}, style, cv::Scalar(255, 255, 255));
  cv::Mat mask;
  cv::extractChannel(canvas, mask, 0);
  cv::Mat turned;
  cv::rotate(mask, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  // Blend through the rendered coverage so the text sits on any background.
  const int x0 = centre.x - turned.cols / 2;
  const int y0 = centre.y - turned.rows / 2;
  for (int y = 0; y < turned.rows; ++y) {
    const int iy = y0 + y;
    if (iy < 0 || iy >= img.rows) continue;
    for (int x = 0; x < turned.cols; ++x) {
      const int ix = x0 + x;
      if (ix < 0 || ix >= img.cols) continue;
      const double alpha = turned.at<std::uint8_t>(y, x) / 255.0;
      if (alpha <= 0) continue;
      auto& px = img.at<cv::Vec3b>(iy, ix);
      for (int c = 0; c < 3; ++c) {
        px[c] = cv::saturate_cast<std::uint8_t>(px[c] * (1 - alpha) + color[c] * alpha);
      }
    }
  }
}

void draw_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& color, double width) {
  cv::line(img, sub(a), sub(b), color, thick(width), cv::LINE_AA, kShift);
}

void draw_polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& color, double width,
                   LineStyle style) {
  if (style == LineStyle::None || pts.size() < 2) return;
  if (style == LineStyle::Solid) {
    std::vector<cv::Point> fixed;
    fixed.reserve(pts.size());
    for (const auto& p : pts) fixed.push_back(sub(p));
    cv::polylines(img, fixed, false, color, thick(width), cv::LINE_AA, kShift);
    return;
  }
  // Dashes follow the arc length so that they stay even along curves.
  const double on = std::max(8.0, 5.0 * width);
  const double off = std::max(5.0, 3.0 * width);
  double phase = 0;  // distance into the current on+off period
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const cv::Point2d a = pts[i - 1];
    const cv::Point2d d = pts[i] - a;
    const double len = std::hypot(d.x, d.y);
    double s = 0;
    while (s < len) {
      const bool drawing = phase < on;
      const double left = drawing ? on - phase : on + off - phase;
      const double step = std::min(left, len - s);
      if (drawing) draw_line(img, a + d * (s / len), a + d * ((s + step) / len), color, width);
      s += step;
      phase += step;
      if (phase >= on + off) phase = 0;
    }
  }
}

void draw_marker(cv::Mat& img, cv::Point2d at, Marker marker, double size, const cv::Scalar& color,
                 double width) {
  const double r = size;
  switch (marker) {
    case Marker::None:
      return;
    case Marker::Circle:
      cv::circle(img, sub(at), static_cast<int>(std::lround(r * kSub)), color, cv::FILLED, cv::LINE_AA,
                 kShift);
      return;
    case Marker::Square: {
      const std::vector<cv::Point> pts{sub(at + cv::Point2d(-r, -r)), sub(at + cv::Point2d(r, -r)),
                                       sub(at + cv::Point2d(r, r)), sub(at + cv::Point2d(-r, r))};
      cv::fillConvexPoly(img, pts, color, cv::LINE_AA, kShift);
      return;
    }
    case Marker::Diamond: {
      const double q = r * 1.3;
      const std::vector<cv::Point> pts{sub(at + cv::Point2d(0, -q)), sub(at + cv::Point2d(q, 0)),
                                       sub(at + cv::Point2d(0, q)), sub(at + cv::Point2d(-q, 0))};
      cv::fillConvexPoly(img, pts, color, cv::LINE_AA, kShift);
      return;
    }
    case Marker::Cross:
      draw_line(img, at + cv::Point2d(-r, -r), at + cv::Point2d(r, r), color, width);
      draw_line(img, at + cv::Point2d(-r, r), at + cv::Point2d(r, -r), color, width);
      return;
    case Marker::Plus:
      draw_line(img, at + cv::Point2d(-r, 0), at + cv::Point2d(r, 0), color, width);
      draw_line(img, at + cv::Point2d(0, -r), at + cv::Point2d(0, r), color, width);
      return;
  }
}

double ScaleMap::operator()(double v) const {
  const double t = log ? (std::log(v) - std::log(lo)) / (std::log(hi) - std::log(lo)) : (v - lo) / (hi - lo);
  return p0 + t * (p1 - p0);
}

double ScaleMap::inverse(double p) const {
  const double t = (p - p0) / (p1 - p0);
  return log ? std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo))) : lo + t * (hi - lo);
}

int Ticks::max_label_width(const TextStyle& style) const {
  int w = 0;
  for (const auto& l : labels) w = std::max(w, text_size(l, style).width);
  return w;
}

std::string format_tick(double value, double step) {
  if (std::abs(value) < std::abs(step) * 1e-9) return "0";
  int decimals = 0;
  while (decimals < 7) {
    const double scaled = std::abs(step) * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
    ++decimals;
  }
  if (decimals >= 7 || std::abs(value) >= 1e7) return fmt::format("{:.3g}", value);
  return fmt::format("{:.{}f}", value, decimals);
}

Ticks linear_ticks(double lo, double hi, double step, int target) {
  if (!(step > 0)) step = nice_step(lo, hi, target);
  Ticks t;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int i = 0;; ++i) {
    const double v = first + i * step;
    if (v > hi + 1e-9 * step || i > 1000) break;
    t.values.push_back(v);
    t.labels.push_back(format_tick(v, step));
  }
  return t;
}

Ticks log_ticks(double lo, double hi) {
  Ticks t;
  const int e0 = static_cast<int>(std::floor(std::log10(lo)));
  const int e1 = static_cast<int>(std::ceil(std::log10(hi)));
  // Mantissas per decade: fewer over many decades, more over less than one.
  const std::vector<double> sparse{1.0}, normal{1.0, 2.0, 5.0}, dense{1.0, 1.5, 2.0, 3.0, 5.0, 7.0};
  const auto fill = [&](const std::vector<double>& mantissas) {
    t = {};
    for (int e = e0; e <= e1; ++e) {
      for (const double m : mantissas) {
        const double v = m * std::pow(10.0, e);
        if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
        t.values.push_back(v);
        t.labels.push_back(fmt::format("{:g}", v));
      }
    }
  };
  fill(e1 - e0 > 3 ? sparse : normal);
  if (t.values.size() < 4) fill(dense);
  return t;
}

void resolve_range(const PlotAxis& axis, double data_lo, double data_hi, const char* key, double& lo,
                   double& hi) {
  lo = axis.min.value_or(data_lo);
  hi = axis.max.value_or(data_hi);
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    throw ConfigError(key, "no finite data to scale the axis and no limits given");
  }
  if (axis.min && axis.max && !(hi > lo)) throw ConfigError(key, "max must be greater than min");
  if (!(hi > lo)) {  // constant data: give it room
    const double half = std::max(std::abs(lo) * 0.1, 1e-12) + (lo == 0 ? 1.0 : 0.0);
    if (!axis.min) lo -= half;
    if (!axis.max) hi += half;
    if (!(hi > lo)) throw ConfigError(key, "max must be greater than min");
  }
  if (axis.tick_step && !(*axis.tick_step > 0)) throw ConfigError(key, "tick_step must be positive");
  const double step = axis.tick_step.value_or(nice_step(lo, hi));
  if (!axis.min) lo = std::floor(lo / step + 1e-9) * step;
  if (!axis.max) hi = std::ceil(hi / step - 1e-9) * step;
}

std::vector<std::string> wrap_text(const std::string& text, const TextStyle& style, int max_width) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {  // each explicit line, then greedy by words
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string line;
    std::size_t i = start;
    while (i < end) {
      const std::size_t j = std::min(text.find(' ', i), end);
      const std::string word = text.substr(i, j - i);
      std::string longer = line;
      if (!longer.empty()) longer += ' ';
      longer += word;
      if (!line.empty() && text_size(longer, style).width > max_width) {
        lines.push_back(line);
        line = word;
      } else {
        line = longer;
      }
      i = j + 1;
    }
    if (!line.empty()) lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

namespace {
int title_line_height(const Fonts& fonts) { return static_cast<int>(fonts.title.px * 1.5); }
}  // namespace

int title_height(const std::string& title, const Fonts& fonts, int figure_width) {
  if (title.empty()) return fonts.pad * 2;
  const auto lines = wrap_text(title, fonts.title, figure_width - 4 * fonts.pad);
  return static_cast<int>(lines.size()) * title_line_height(fonts) + fonts.pad * 3;
}

void draw_title(cv::Mat& img, const std::string& title, const Fonts& fonts) {
  int y = fonts.pad * 2;
  const int max_width = img.cols - 4 * fonts.pad;
  for (const auto& line : wrap_text(title, fonts.title, max_width)) {
    TextStyle style = fonts.title;  // a single word wider than the figure is shrunk to fit
    const int width = text_size(line, style).width;
    if (width > max_width) style.px *= static_cast<double>(max_width) / width;
    put_text(img, line, {img.cols / 2, y}, style, kBlack, HAlign::Center, VAlign::Top);
    y += title_line_height(fonts);
  }
}

int left_margin(const Ticks& yt, const std::string& y_title, const Fonts& fonts) {
  const int title = y_title.empty() ? 0 : static_cast<int>(fonts.label.px * 1.5) + fonts.pad;
  return fonts.pad * 2 + title + yt.max_label_width(fonts.tick) + fonts.pad + kTickLength;
}

int bottom_margin(const std::string& x_title, const Fonts& fonts) {
  const int title = x_title.empty() ? 0 : static_cast<int>(fonts.label.px * 1.4) + fonts.pad;
  return kTickLength + fonts.pad + static_cast<int>(fonts.tick.px) + fonts.pad + title + fonts.pad;
}

void draw_axes(cv::Mat& img, const cv::Rect& plot, const ScaleMap& xs, const ScaleMap& ys, const Ticks& xt,
               const Ticks& yt, const std::string& x_title, const std::string& y_title, bool grid,
               const Fonts& fonts) {
  const double left = plot.x, right = plot.x + plot.width - 1;
  const double top = plot.y, bottom = plot.y + plot.height - 1;
  if (grid) {
    for (double v : xt.values) draw_line(img, {xs(v), top}, {xs(v), bottom}, kGridGrey, 1);
    for (double v : yt.values) draw_line(img, {left, ys(v)}, {right, ys(v)}, kGridGrey, 1);
  }
  for (std::size_t i = 0; i < xt.values.size(); ++i) {
    const double x = xs(xt.values[i]);
    draw_line(img, {x, bottom}, {x, bottom + kTickLength}, kBlack, 1);
    put_text(img, xt.labels[i],
             {static_cast<int>(std::lround(x)), static_cast<int>(bottom) + kTickLength + fonts.pad},
             fonts.tick, kBlack, HAlign::Center, VAlign::Top);
  }
  for (std::size_t i = 0; i < yt.values.size(); ++i) {
    const double y = ys(yt.values[i]);
    draw_line(img, {left - kTickLength, y}, {left, y}, kBlack, 1);
    put_text(img, yt.labels[i],
             {static_cast<int>(left) - kTickLength - fonts.pad, static_cast<int>(std::lround(y))}, fonts.tick,
             kBlack, HAlign::Right, VAlign::Middle);
  }
  cv::rectangle(img, plot, kBlack, 1, cv::LINE_8);
  if (!x_title.empty()) {
    const int y = static_cast<int>(bottom) + kTickLength + fonts.pad * 3 + static_cast<int>(fonts.tick.px);
    put_text(img, x_title, {plot.x + plot.width / 2, y}, fonts.label, kBlack, HAlign::Center, VAlign::Top);
  }
  if (!y_title.empty()) {
    const int x = plot.x - kTickLength - fonts.pad * 2 - yt.max_label_width(fonts.tick) -
                  static_cast<int>(fonts.label.px * 0.75);
    put_text_vertical(img, y_title, {x, plot.y + plot.height / 2}, fonts.label, kBlack);
  }
}

namespace {
int swatch_width(const Fonts& fonts) { return static_cast<int>(fonts.legend.px * 2.6); }
int row_height(const std::vector<LegendEntry>& entries, const Fonts& fonts) {
  double h = fonts.legend.px * 1.2;
  for (const auto& e : entries) h = std::max(h, e.marker_size * 2 + 2);
  return static_cast<int>(h) + fonts.pad;
}
int entry_width(const LegendEntry& e, const Fonts& fonts) {
  return swatch_width(fonts) + fonts.pad * 2 + text_size(e.label, fonts.legend).width;
}
}  // namespace

cv::Size legend_size(const std::vector<LegendEntry>& entries, const Fonts& fonts, bool row) {
  if (entries.empty()) return {0, 0};
  const int rh = row_height(entries, fonts);
  if (row) {
    int w = fonts.pad;
    for (const auto& e : entries) w += entry_width(e, fonts) + fonts.pad * 3;
    return {w, rh + fonts.pad};
  }
  int w = 0;
  for (const auto& e : entries) w = std::max(w, entry_width(e, fonts));
  return {w + fonts.pad * 2, static_cast<int>(entries.size()) * rh + fonts.pad};
}

bool legend_row_fits(const std::vector<LegendEntry>& entries, const Fonts& fonts, int figure_width) {
  return legend_size(entries, fonts, true).width <= figure_width - 2 * fonts.pad;
}

void draw_legend(cv::Mat& img, const std::vector<LegendEntry>& entries, const cv::Rect& plot,
                 LegendPosition position, cv::Point below, const Fonts& fonts) {
  if (entries.empty() || position == LegendPosition::Hidden) return;
  const bool row = position == LegendPosition::Below && legend_row_fits(entries, fonts, img.cols);
  const cv::Size size = legend_size(entries, fonts, row);
  const int m = fonts.pad * 2;
  cv::Point origin = below;
  switch (position) {
    case LegendPosition::TopRight:
      origin = {plot.x + plot.width - size.width - m, plot.y + m};
      break;
    case LegendPosition::TopLeft:
      origin = {plot.x + m, plot.y + m};
      break;
    case LegendPosition::BottomRight:
      origin = {plot.x + plot.width - size.width - m, plot.y + plot.height - size.height - m};
      break;
    case LegendPosition::BottomLeft:
      origin = {plot.x + m, plot.y + plot.height - size.height - m};
      break;
    case LegendPosition::Below:
      origin = {below.x - size.width / 2, below.y};
      break;
    case LegendPosition::Hidden:
      return;
  }
  const cv::Rect box(origin, size);
  if (!row) {
    cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1);
  }
  const int rh = row_height(entries, fonts);
  const int sw = swatch_width(fonts);
  cv::Point at = origin + cv::Point(fonts.pad, fonts.pad / 2);
  for (const auto& e : entries) {
    const double cy = at.y + rh / 2.0;
    const cv::Point2d s0(at.x, cy), s1(at.x + sw, cy);
    switch (e.kind) {
      case LegendEntry::Kind::Line:
        if (e.casing) draw_line(img, s0, s1, cv::Scalar(40, 40, 40), e.width + 2);
        if (e.line != LineStyle::None) {
          draw_polyline(img, {s0, s1}, e.color, e.width,
                        e.line == LineStyle::Dashed ? LineStyle::Solid : e.line);
          if (e.line == LineStyle::Dashed) {  // two short dashes read as "dashed" in a short swatch
            cv::rectangle(img,
                          cv::Rect(at.x + sw / 3, static_cast<int>(cy) - thick(e.width), sw / 6,
                                   2 * thick(e.width) + 1),
                          cv::Scalar(255, 255, 255), cv::FILLED);
            cv::rectangle(img,
                          cv::Rect(at.x + 2 * sw / 3, static_cast<int>(cy) - thick(e.width), sw / 6,
                                   2 * thick(e.width) + 1),
                          cv::Scalar(255, 255, 255), cv::FILLED);
          }
        }
        draw_marker(img, (s0 + s1) / 2, e.marker, e.marker_size, e.color, e.width);
        break;
      case LegendEntry::Kind::Patch: {
        const int hh = static_cast<int>(fonts.legend.px * 0.6);
        const cv::Rect patch(at.x, static_cast<int>(cy) - hh, sw, 2 * hh);
        cv::rectangle(img, patch, e.color, cv::FILLED);
        cv::rectangle(img, patch, cv::Scalar(90, 90, 90), 1);
        break;
      }
      case LegendEntry::Kind::Marker:
        draw_marker(img, (s0 + s1) / 2, e.marker, e.marker_size + 2, cv::Scalar(255, 255, 255), e.width + 3);
        draw_marker(img, (s0 + s1) / 2, e.marker, e.marker_size, e.color, e.width);
        break;
    }
    put_text(img, e.label, {at.x + sw + fonts.pad * 2, static_cast<int>(cy)}, fonts.legend, kBlack,
             HAlign::Left, VAlign::Middle);
    if (row) {
      at.x += entry_width(e, fonts) + fonts.pad * 3;
    } else {
      at.y += rh;
    }
  }
}

namespace {
Ticks bar_ticks(bool log, double vmin, double vmax) {
  return log ? log_ticks(vmin, vmax) : linear_ticks(vmin, vmax, 0, 7);
}
}  // namespace

int color_bar_extent(int bar_width, bool log, double vmin, double vmax, const std::string& label,
                     const Fonts& fonts) {
  const int text = bar_ticks(log, vmin, vmax).max_label_width(fonts.tick);
  const int title = label.empty() ? 0 : static_cast<int>(fonts.label.px * 1.5) + fonts.pad;
  return bar_width + kTickLength + fonts.pad + text + fonts.pad * 2 + title;
}

void draw_color_bar(cv::Mat& img, const cv::Rect& bar, ColorMap map, bool log, double vmin, double vmax,
                    const std::string& label, const Fonts& fonts) {
  for (int y = 0; y < bar.height; ++y) {
    const double t = 1.0 - (y + 0.5) / bar.height;
    cv::line(img, {bar.x, bar.y + y}, {bar.x + bar.width - 1, bar.y + y}, bgr(color_at(map, t)), 1,
             cv::LINE_8);
  }
  cv::rectangle(img, bar, kBlack, 1);
  const Ticks ticks = bar_ticks(log, vmin, vmax);
  const ScaleMap s{vmin, vmax, static_cast<double>(bar.y + bar.height - 1), static_cast<double>(bar.y), log};
  const int right = bar.x + bar.width;
  for (std::size_t i = 0; i < ticks.values.size(); ++i) {
    const double y = s(ticks.values[i]);
    draw_line(img, {static_cast<double>(right), y}, {static_cast<double>(right + kTickLength), y}, kBlack, 1);
    put_text(img, ticks.labels[i], {right + kTickLength + fonts.pad, static_cast<int>(std::lround(y))},
             fonts.tick, kBlack, HAlign::Left, VAlign::Middle);
  }
  if (!label.empty()) {
    const int x = right + kTickLength + fonts.pad * 3 + ticks.max_label_width(fonts.tick) +
                  static_cast<int>(fonts.label.px * 0.75);
    put_text_vertical(img, label, {x, bar.y + bar.height / 2}, fonts.label, kBlack);
  }
}

}  // namespace omniprof::plot_detail
