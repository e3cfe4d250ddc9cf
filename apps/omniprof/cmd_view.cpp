// SPDX-License-Identifier: BSD-3-Clause
// `omniprof view`: a PNG picture of a point cloud.
#include <fmt/format.h>

#include <vector>

#include "commands.hpp"
#include "number_option.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/io/cloud_reader.hpp"
#include "omniprof/plot/cloud_view.hpp"

namespace omniprof::cli {
namespace {

struct ViewArgs {
  std::string cloud;
  std::string output;
  std::string color_by = "none";
  std::string title;
  int width = 1600;
  int height = 1000;
  double azimuth = -60;
  double elevation = 35;
  double cut_above = 0;
  bool json = false;
};

int run(const ViewArgs& a, bool cut_given) {
  CloudFieldSet fields;
  const auto cloud = read_cloud(a.cloud, &fields);
  std::vector<Eigen::Vector3f> points;
  std::vector<float> values;
  points.reserve(cloud.size());
  for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
  CloudViewOptions o;
  o.figure = {a.width, a.height, 1.0, a.title.empty() ? a.cloud : a.title};
  o.azimuth_deg = a.azimuth;
  o.elevation_deg = a.elevation;
  if (cut_given) o.cut_above = a.cut_above;
  // A field the file lacks reads as 0 everywhere: a uniform colour under a made-up scale.
  if ((a.color_by == "range_sigma" && !fields.range_sigma) ||
      (a.color_by == "intensity" && !fields.intensity)) {
    throw ConfigError("color-by",
                      fmt::format("{} holds no {} field; colour by height or none", a.cloud, a.color_by));
  }
  if (a.color_by == "range_sigma") {
    for (const auto& p : cloud) values.push_back(p.range_sigma * 1e3F);
    o.value_label = "predicted range sigma (mm)";
  } else if (a.color_by == "intensity") {
    for (const auto& p : cloud) values.push_back(p.intensity);
    o.value_label = "peak intensity (grey levels)";
  } else if (a.color_by == "height") {
    for (const auto& p : cloud) values.push_back(p.z);
    o.value_label = "height z (m)";
  }
  write_png(a.output, render_cloud_view(points, values, o));
  if (a.json) {
    print_json({{"points", cloud.size()}, {"output", a.output}, {"width", a.width}, {"height", a.height}});
  } else {
    fmt::print("{} points -> {}\n", cloud.size(), a.output);
  }
  return 0;
}

}  // namespace

void register_view(CLI::App& app, Action& action) {
  auto a = std::make_shared<ViewArgs>();
  auto* cmd = app.add_subcommand("view", "A PNG picture of a point cloud (.ply, .obj, .pcd)");
  cmd->add_option("CLOUD", a->cloud, "Point cloud")->required();
  cmd->add_option("--output,-o", a->output, "PNG file to write")->required();
  cmd->add_option("--color-by", a->color_by, "none, height, intensity or range_sigma")
      ->check(CLI::IsMember({"none", "height", "intensity", "range_sigma"}))
      ->capture_default_str();
  cmd->add_option("--title", a->title, "Title (default: the cloud's file name)");
  cmd->add_option("--width", a->width, "Picture width, pixels")
      ->capture_default_str()
      ->check(number_in(64, 8192));
  cmd->add_option("--height", a->height, "Picture height, pixels")
      ->capture_default_str()
      ->check(number_in(64, 8192));
  cmd->add_option("--azimuth", a->azimuth, "Camera azimuth around +Z from +X, degrees")
      ->check(number_in(-360.0, 360.0))
      ->capture_default_str();
  cmd->add_option("--elevation", a->elevation, "Camera elevation, degrees")
      ->check(number_in(-90.0, 90.0))
      ->capture_default_str();
  auto* cut = cmd->add_option("--cut-above", a->cut_above, "Leave out points above this height z, metres");
  cmd->add_flag("--json", a->json, "Print one JSON object on stdout");
  cmd->callback([&action, a, cut] { action = [a, cut] { return run(*a, cut->count() > 0); }; });
}

}  // namespace omniprof::cli
