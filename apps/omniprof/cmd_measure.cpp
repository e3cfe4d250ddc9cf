// SPDX-License-Identifier: BSD-3-Clause
// `omniprof measure board`: the paper's validation (Section 3.3, Table 6, Figure 12):
// a square board's side measured in every frame with the calibrated model.
#include <fmt/format.h>

#include <optional>

#include "commands.hpp"
#include "number_option.hpp"
#include "omniprof/calibration/board_measurement.hpp"
#include "omniprof/calibration/target_observations.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/io/rgb_image.hpp"
#include "omniprof/plot/plot.hpp"
#include "target_options.hpp"

namespace omniprof::cli {
namespace {

struct BoardOptions {
  std::string dataset;
  std::string sensor;
  std::string plot;
  double side = 0.310;
  bool json = false;
  bool samples = false;
  TargetOptions target;
  double direction_tolerance = BoardMeasurementSettings{}.direction_tolerance;
};

// Figure 12 in one panel: the measured side against distance, a series per direction.
void write_plot(const BoardMeasurement& m, const std::string& png) {
  LinePlot plot;
  plot.figure.title =
      fmt::format("Board side against distance (nominal {:.1f} mm): mean {:.3f} mm, std {:.3f} mm",
                  m.nominal * 1e3, m.mean * 1e3, m.std * 1e3);
  plot.x.title = "distance (m)";
  plot.y.title = "measured side (mm)";
  double lo = m.samples.front().distance, hi = lo;
  const Marker markers[] = {Marker::Circle, Marker::Square, Marker::Diamond, Marker::Cross, Marker::Plus};
  std::size_t k = 0;
  for (const auto& d : m.directions) {
    PlotSeries s;
    s.label = fmt::format("alpha = {:.2f} deg", d.direction_deg);
    s.marker = markers[k++ % std::size(markers)];
    for (std::size_t i : d.samples) {
      s.x.push_back(m.samples[i].distance);
      s.y.push_back(m.samples[i].side * 1e3);
      s.y_error.push_back(m.samples[i].sigma * 1e3);
      lo = std::min(lo, m.samples[i].distance);
      hi = std::max(hi, m.samples[i].distance);
    }
    plot.series.push_back(std::move(s));
  }
  PlotSeries nominal;
  nominal.label = "nominal";
  nominal.x = {lo, hi};
  nominal.y = {m.nominal * 1e3, m.nominal * 1e3};
  nominal.line = LineStyle::Dashed;
  nominal.color = Rgb{0, 0, 0};
  plot.series.push_back(std::move(nominal));
  plot.legend = LegendPosition::Below;
  write_png(png, render_line_plot(plot));
}

int board(const BoardOptions& o) {
  if (!(o.side > 0)) throw ConfigError("side", "must be a positive length in metres");
  DatasetReaderOptions ropts;
  if (!o.sensor.empty()) ropts.sensor = o.sensor;
  const DatasetReader reader(o.dataset, ropts);
  const SensorConfig& sensor = reader.sensor();
  const TargetObservations obs = observe_segments(
      reader, o.target, o.side, "board", "capture frames in which the laser crosses the whole board");
  BoardMeasurementSettings ms;
  ms.nominal = o.side;
  ms.direction_tolerance = o.direction_tolerance;
  const BoardMeasurement m = measure_board(sensor, obs.segments, ms);
  std::vector<FrameRejection> rejected = obs.rejected;
  rejected.insert(rejected.end(), m.rejected.begin(), m.rejected.end());
  if (!o.plot.empty()) write_plot(m, o.plot);
  if (o.json) {
    nlohmann::json dirs = nlohmann::json::array();
    for (const auto& d : m.directions) {
      dirs.push_back({{"direction_deg", d.direction_deg},
                      {"count", d.count},
                      {"mean", d.mean},
                      {"std", d.std},
                      {"mean_error", d.mean_error},
                      {"distance_min", d.distance_min},
                      {"distance_max", d.distance_max}});
    }
    nlohmann::json samples = nlohmann::json::array();
    for (const auto& s : m.samples) {
      samples.push_back({{"frame", s.frame},
                         {"side", s.side},
                         {"sigma", s.sigma},
                         {"distance", s.distance},
                         {"direction_deg", s.direction_deg}});
    }
    nlohmann::json rej = nlohmann::json::array();
    for (const auto& r : rejected) rej.push_back({{"frame", r.frame}, {"reason", r.reason}});
    print_json({{"nominal", m.nominal},
                {"frames", obs.frames},
                {"measured", m.samples.size()},
                {"mean", m.mean},
                {"std", m.std},
                {"mean_error", m.mean_error},
                {"directions", dirs},
                {"samples", samples},
                {"rejected", rejected.size()},
                {"rejections", rej}});
  } else {
    fmt::print("Board side, nominal {:.2f} mm: {} measurements in {} frames ({} rejected)\n", m.nominal * 1e3,
               m.samples.size(), obs.frames, rejected.size());
    fmt::print("  {:>9} {:>6} {:>11} {:>9} {:>10} {:>15}\n", "direction", "count", "mean (mm)", "std (mm)",
               "error (mm)", "distance (m)");
    for (const auto& d : m.directions) {
      fmt::print("  {:>8.2f}d {:>6} {:>11.3f} {:>9.3f} {:>+10.3f} {:>7.2f} - {:<5.2f}\n", d.direction_deg,
                 d.count, d.mean * 1e3, d.std * 1e3, d.mean_error * 1e3, d.distance_min, d.distance_max);
    }
    fmt::print("  {:>9} {:>6} {:>11.3f} {:>9.3f} {:>+10.3f}\n", "all", m.samples.size(), m.mean * 1e3,
               m.std * 1e3, m.mean_error * 1e3);
    if (o.samples) {
      fmt::print("\n  {:>7} {:>9} {:>12} {:>11} {:>10}\n", "frame", "direction", "distance (m)", "side (mm)",
                 "sigma (mm)");
      for (const auto& d : m.directions) {
        for (std::size_t i : d.samples) {
          const auto& s = m.samples[i];
          fmt::print("  {:>7} {:>8.2f}d {:>12.3f} {:>11.3f} {:>10.3f}\n", s.frame, s.direction_deg,
                     s.distance, s.side * 1e3, s.sigma * 1e3);
        }
      }
    }
  }
  for (const auto& r : rejected)
    fmt::print(stderr, "omniprof: frame {} not measured: {}\n", r.frame, r.reason);
  return 0;
}

}  // namespace

void register_measure(CLI::App& app, Action& action) {
  auto* measure = app.add_subcommand("measure", "Validation measurements with a calibrated sensor");
  measure->require_subcommand(1);
  auto o = std::make_shared<BoardOptions>();
  auto* cmd =
      measure->add_subcommand("board", "A square board's side per frame, per direction and against distance");
  cmd->add_option("DATASET", o->dataset, "Dataset of board frames")->required();
  cmd->add_option("--sensor", o->sensor, "Calibrated sensor file (default: DATASET/sensor.json)");
  cmd->add_option("--side", o->side, "The board's true side, metres")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_option("--direction-tolerance", o->direction_tolerance,
                  "Degrees within which measurements form one direction")
      ->check(above(0.0, 180.0))
      ->capture_default_str();
  cmd->add_flag("--samples", o->samples, "Also list every measurement");
  cmd->add_option("--plot", o->plot,
                  "Write the side against distance per direction (PNG, like the paper's Figure 12)");
  add_target_options(cmd, o->target);
  cmd->add_flag("--json", o->json, "Print one JSON object on stdout");
  cmd->callback([&action, o] {
    check_target_options(o->target);
    action = [o] { return board(*o); };
  });
}

}  // namespace omniprof::cli
