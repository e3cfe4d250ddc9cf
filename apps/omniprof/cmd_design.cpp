// SPDX-License-Identifier: BSD-3-Clause
// `omniprof design`: mirror curvature and baseline from specifications.
#include <fmt/format.h>

#include "commands.hpp"
#include "number_option.hpp"
#include "omniprof/core/design.hpp"
#include "omniprof/plot/design_figures.hpp"

namespace omniprof::cli {
namespace {

struct DesignOptions {
  DesignSpec spec;
  double frame_rate = 0;
  double depth_of_field = 0;
  std::string sweep_dir;
  bool json = false;
};

void print_text(const DesignSpec& s, const Design& d) {
  fmt::print("Sensor design for {:.3f} m max range, {:.2f} mm max error\n", s.max_range, s.max_error * 1e3);
  fmt::print("camera {} x {} px, pixel {:.2f} um, magnification {:.3f}\n\n", s.width, s.height,
             s.pixel_size * 1e6, s.magnification);
  const auto row = [](const char* name, const std::string& value, const char* unit) {
    fmt::print("  {:<28} {:>12} {}\n", name, value, unit);
  };
  row("mirror curvature a", fmt::format("{:.3f}", d.curvature), "1/m");
  row("mirror focal length F", fmt::format("{:.4f}", d.focal_length * 1e3), "mm");
  row("baseline b", fmt::format("{:.2f}", d.baseline * 1e3), "mm");
  row("mirror diameter D_M", fmt::format("{:.3f}", d.mirror_diameter * 1e3), "mm");
  row("mirror depth (rim sag)", fmt::format("{:.3f}", d.mirror_depth * 1e3), "mm");
  row("max range error @ max range", fmt::format("{:.3f}", d.max_range_error * 1e3), "mm");
  row("max angle error @ max range", fmt::format("{:.4f}", d.max_angle_error_deg), "deg");
  row("samples per profile", fmt::format("{}", d.samples_per_profile), "");
  if (d.profiles_per_second) {
    row("profiles per second", fmt::format("{:.1f}", *d.profiles_per_second), "1/s");
    row("samples per second", fmt::format("{:.0f}", *d.samples_per_second), "1/s");
  }
}

nlohmann::json to_json(const Design& d) {
  nlohmann::json j = {
      {"curvature", d.curvature},
      {"focal_length", d.focal_length},
      {"baseline", d.baseline},
      {"mirror_diameter", d.mirror_diameter},
      {"mirror_depth", d.mirror_depth},
      {"max_range_error", d.max_range_error},
      {"max_angle_error_deg", d.max_angle_error_deg},
      {"samples_per_profile", d.samples_per_profile},
      {"warnings", d.warnings},
  };
  if (d.profiles_per_second) {
    j["profiles_per_second"] = *d.profiles_per_second;
    j["samples_per_second"] = *d.samples_per_second;
  }
  return j;
}

}  // namespace

void register_design(CLI::App& app, Action& action) {
  auto opts = std::make_shared<DesignOptions>();
  auto* cmd =
      app.add_subcommand("design", "Mirror curvature and baseline from specifications (paper eqs. 11-15)");
  auto& s = opts->spec;
  cmd->add_option("--max-range", s.max_range, "Maximum range d_MAX, metres")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_option("--max-error", s.max_error, "Range error allowed at the maximum range, metres")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_option("--width", s.width, "Camera width, pixels")
      ->check(number_in(1, 65536))
      ->capture_default_str();
  cmd->add_option("--height", s.height, "Camera height, pixels")
      ->check(number_in(1, 65536))
      ->capture_default_str();
  cmd->add_option("--pixel-size", s.pixel_size, "Pixel size, metres")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_option("--magnification", s.magnification, "Telecentric lens magnification M")
      ->check(above(0.0))
      ->capture_default_str();
  cmd->add_option("--rays", s.rays, "Radial directions per frame")
      ->check(number_in(1, 1 << 20))
      ->capture_default_str();
  cmd->add_option("--fan", s.fan_deg, "Laser fan, degrees")->check(above(0.0, 360.0))->capture_default_str();
  auto* rate = cmd->add_option("--frame-rate", opts->frame_rate, "Camera frame rate, frames per second")
                   ->check(above(0.0));
  auto* dof = cmd->add_option("--depth-of-field", opts->depth_of_field,
                              "Lens depth of field, metres: warn when the mirror is deeper")
                  ->check(above(0.0));
  cmd->add_option("--sweep", opts->sweep_dir,
                  "Write DIR/error_map.png (paper Figure 5) and DIR/angle_error.png (Figure 6a)");
  cmd->add_flag("--json", opts->json, "Print one JSON object on stdout");
  cmd->callback([&action, opts, rate, dof] {
    action = [opts, rate, dof] {
      DesignSpec spec = opts->spec;
      if (rate->count() > 0) spec.frame_rate = opts->frame_rate;
      if (dof->count() > 0) spec.depth_of_field = opts->depth_of_field;
      const Design design = compute_design(spec);
      for (const auto& w : design.warnings) fmt::print(stderr, "omniprof: warning: {}\n", w);
      std::optional<DesignFigureFiles> figures;
      if (!opts->sweep_dir.empty()) figures = write_design_figures(sweep_design(spec), opts->sweep_dir);
      if (opts->json) {
        auto doc = to_json(design);
        if (figures) {
          doc["figures"] = {{"error_map", figures->error_map.string()},
                            {"angle_error", figures->angle_error.string()}};
        }
        print_json(doc);
      } else {
        print_text(spec, design);
        if (figures) {
          fmt::print("\nfigures\n  {}\n  {}\n", figures->error_map.string(), figures->angle_error.string());
        }
      }
      return 0;
    };
  });
}

}  // namespace omniprof::cli
