// SPDX-License-Identifier: BSD-3-Clause
// `omniprof extract`: one frame's laser peaks to CSV, optionally drawn on the frame.
#include <fmt/format.h>

#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "commands.hpp"
#include "image_input.hpp"
#include "number_option.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/extractor.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "omniprof/io/atomic_file.hpp"

namespace omniprof::cli {
namespace {

struct ExtractCliOptions {
  std::string image;
  std::string sensor;
  std::string output;
  std::string overlay;
  std::string selection = "strongest";
  int max_width = ExtractorOptions{}.max_width;
  double noise_sigma = ExtractorOptions{}.noise_sigma;
  bool json = false;
};

std::string to_csv(const Profile& p) {
  std::string text = "ray,radius,intensity,width,sum,sigma,saturated,ambiguous\n";
  for (const Peak& k : p.peaks) {
    text += fmt::format("{},{:.4f},{:.2f},{:.2f},{:.1f},{:.5f},{},{}\n", k.ray, k.radius, k.intensity,
                        k.width, k.sum, k.sigma, k.saturated ? 1 : 0, k.ambiguous ? 1 : 0);
  }
  return text;
}

// The frame in colour with the search band (r_min, r_max), the fan's edges and one dot a
// peak: green, orange when ambiguous, red when saturated; the candidates not chosen (a
// reflection, a glint, a lamp's edge) as magenta rings, so one sees why a ray chose what it chose.
void write_overlay(const FrameView& frame, const SensorConfig& sensor, const Profile& p, AtomicFile& file) {
  const bool mono8 = frame.format == PixelFormat::Mono8;
  const cv::Mat raw(frame.height, frame.width, mono8 ? CV_8UC1 : CV_16UC1,
                    const_cast<std::uint8_t*>(frame.data), static_cast<std::size_t>(frame.stride));
  cv::Mat grey;
  raw.convertTo(grey, CV_8U, 255.0 / frame.max_value());
  cv::Mat img;
  cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
  const SensorModel model(sensor);
  const int shift = 4;  // subpixel drawing
  const auto at = [&](double r, double phi) {
    return cv::Point(static_cast<int>(std::lround((sensor.center.x() + r * std::cos(phi)) * (1 << shift))),
                     static_cast<int>(std::lround((sensor.center.y() + r * std::sin(phi)) * (1 << shift))));
  };
  const int thick = std::max(1, frame.width / 1200);
  const cv::Point centre = at(0, 0);
  const cv::Scalar band(255, 200, 0);  // BGR: light blue
  for (double r : {sensor.extraction.r_min, sensor.extraction.r_max}) {
    cv::circle(img, centre, static_cast<int>(std::lround(r * (1 << shift))), band, thick, cv::LINE_AA, shift);
  }
  const double deg = std::numbers::pi / 180.0;
  for (double a : {sensor.fan_start_deg, sensor.fan_end_deg}) {
    cv::line(img, at(sensor.extraction.r_min, a * deg), at(sensor.extraction.r_max, a * deg), band, thick,
             cv::LINE_AA, shift);
  }
  const int dot = std::max(2, frame.width / 600);
  const cv::Scalar rejected(255, 0, 255);  // BGR: magenta
  for (const RejectedPeak& k : p.rejected) {
    cv::circle(img, at(k.radius, model.ray_angle(k.ray)), dot << shift, rejected, thick, cv::LINE_AA, shift);
  }
  for (const Peak& k : p.peaks) {
    const cv::Scalar colour = k.saturated   ? cv::Scalar(0, 0, 255)
                              : k.ambiguous ? cv::Scalar(0, 165, 255)
                                            : cv::Scalar(0, 255, 0);
    cv::circle(img, at(k.radius, model.ray_angle(k.ray)), dot << shift, colour, cv::FILLED, cv::LINE_AA,
               shift);
  }
  const double font = std::max(0.5, frame.width / 1600.0);
  const int line = static_cast<int>(28 * font);
  const auto label = [&](int row, const std::string& text, const cv::Scalar& colour) {
    cv::putText(img, text, cv::Point(10, line * (row + 1)), cv::FONT_HERSHEY_SIMPLEX, font, colour, thick,
                cv::LINE_AA);
  };
  label(0, fmt::format("{} peaks on {} rays in the fan", p.rays_with_peak, p.rays_in_fan),
        cv::Scalar(255, 255, 255));
  label(1, fmt::format("peak ({})", p.rays_with_peak - p.saturated - p.ambiguous), cv::Scalar(0, 255, 0));
  label(2, fmt::format("saturated ({})", p.saturated), cv::Scalar(0, 0, 255));
  label(3, fmt::format("ambiguous ({})", p.ambiguous), cv::Scalar(0, 165, 255));
  label(4, fmt::format("rejected candidate ({})", p.rejected.size()), rejected);
  label(5, "r_min, r_max, fan", band);
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", img, png)) throw IoError(file.target().string() + ": cannot encode the overlay");
  file.write(png.data(), png.size());
}

}  // namespace

void register_extract(CLI::App& app, Action& action) {
  auto opts = std::make_shared<ExtractCliOptions>();
  auto* cmd =
      app.add_subcommand("extract", "One frame's laser peaks along the radial rays (docs/extraction.md)");
  cmd->add_option("IMAGE", opts->image, "8- or 16-bit grey image (PGM, PNG, TIFF)")->required();
  cmd->add_option("--sensor", opts->sensor, "Sensor file (default: the paper's design for the image's size)");
  cmd->add_option("--output", opts->output, "Profile CSV to write")->required();
  cmd->add_option("--overlay", opts->overlay, "PNG to write with the peaks drawn on the frame");
  cmd->add_option("--selection", opts->selection,
                  "Peak a ray reports: strongest, nearest, farthest or continuity")
      ->capture_default_str();
  cmd->add_option("--max-width", opts->max_width, "Cap on the centre-of-mass window, pixels")
      ->check(number_in(1, 4096))
      ->capture_default_str();
  cmd->add_option("--noise-sigma", opts->noise_sigma, "Image noise, grey levels (for the sigma column)")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_flag("--json", opts->json, "Print one JSON object on stdout");
  cmd->callback([&action, opts] {
    action = [opts] {
      ExtractorOptions eo;
      eo.selection = parse_peak_selection(opts->selection);
      eo.max_width = opts->max_width;
      eo.noise_sigma = opts->noise_sigma;
      // Both outputs are opened (under temporary names) before any work and renamed
      // together at the end: a bad --overlay leaves no CSV behind.
      AtomicFile csv(opts->output);
      std::optional<AtomicFile> overlay;
      if (!opts->overlay.empty()) overlay.emplace(opts->overlay);
      eo.keep_rejected = !opts->overlay.empty();
      const ImageInput in = load_image_input(opts->image, opts->sensor);
      const Extractor extractor(in.sensor, eo);
      const Profile p = extractor.extract(in.frame.view());
      csv.write(to_csv(p));
      if (overlay) write_overlay(in.frame.view(), in.sensor, p, *overlay);
      csv.commit();
      if (overlay) overlay->commit();
      if (opts->json) {
        print_json({{"rays_total", p.rays_total},
                    {"rays_in_fan", p.rays_in_fan},
                    {"peaks", p.rays_with_peak},
                    {"rays_without_peak", p.rays_without_peak},
                    {"saturated", p.saturated},
                    {"ambiguous", p.ambiguous},
                    {"output", opts->output}});
      } else {
        fmt::print("{} peaks on {} in-fan rays ({} saturated, {} ambiguous) -> {}\n", p.rays_with_peak,
                   p.rays_in_fan, p.saturated, p.ambiguous, opts->output);
      }
      return 0;
    };
  });
}

}  // namespace omniprof::cli
