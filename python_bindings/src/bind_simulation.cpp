// SPDX-License-Identifier: BSD-3-Clause
// The virtual sensor: frames as numpy arrays plus their ground truth.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "numpy_util.hpp"
#include "omniprof/sim/scene_truth.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/sim/simulation_config.hpp"
#include "omniprof/sim/virtual_sensor.hpp"

namespace omniprof::python {
namespace {

SimulationConfig make_config(const std::string& scene, int frames, std::uint64_t seed,
                             const py::object& config) {
  SimulationConfig c = default_simulation_config(scene);
  if (!config.is_none()) {
    const std::string text = py::isinstance<py::str>(config)
                                 ? config.cast<std::string>()
                                 : py::module_::import("json").attr("dumps")(config).cast<std::string>();
    apply_simulation_json(c, text, "config");
  }
  c.seed = seed;
  if (frames > 0) c.frames = frames;
  validate(c);
  return c;
}

py::array render(VirtualSensor& vs, std::size_t k) {
  if (k >= vs.frame_count()) throw py::index_error("frame index out of range");
  const auto& cam = vs.true_sensor().camera;
  const py::dtype dtype = vs.pixel_format() == PixelFormat::Mono8 ? py::dtype::of<std::uint8_t>()
                                                                  : py::dtype::of<std::uint16_t>();
  py::array out(dtype, {cam.height, cam.width});
  auto* data = static_cast<std::uint8_t*>(out.mutable_data());
  py::gil_scoped_release release;
  vs.render(k, data, out.strides(0));
  return out;
}

py::dict ray_truth_arrays(const VirtualSensor& vs, std::size_t k) {
  const auto truth = vs.ray_truth(k);
  py::array_t<bool> hit(static_cast<py::ssize_t>(truth.size()));
  py::array_t<double> range(static_cast<py::ssize_t>(truth.size()));
  py::array_t<double> radius(static_cast<py::ssize_t>(truth.size()));
  for (std::size_t i = 0; i < truth.size(); ++i) {
    hit.mutable_data()[i] = truth[i].hit;
    range.mutable_data()[i] = truth[i].hit ? truth[i].range : std::nan("");
    radius.mutable_data()[i] = truth[i].hit ? truth[i].radius : std::nan("");
  }
  py::dict d;
  d["hit"] = hit;
  d["range"] = range;
  d["radius"] = radius;
  return d;
}

}  // namespace

void bind_simulation(py::module_& m) {
  m.attr("scenes") = py::cast(simulation_scenes());
  // Registered before VirtualSensor, whose scene_truth returns one: help() then names the
  // Python class, not omniprof::SceneTruth.
  py::class_<SceneTruth> truth(m, "SceneTruth", "Ground truth of a simulated dataset (truth.json).");

  py::class_<VirtualSensor>(m, "VirtualSensor", R"(Renders frames of a scene through the exact forward model.

VirtualSensor(scene, frames=0, seed=1, config=None): scene is one of omniprof.scenes;
config is a dict or JSON text of overrides (docs/simulation.md). render(k) returns
frame k as a numpy array; ray_truth(k) gives the true hit/range/radius of every ray.)")
      .def(py::init([](const std::string& scene, int frames, std::uint64_t seed, const py::object& config) {
             return std::make_unique<VirtualSensor>(make_config(scene, frames, seed, config));
           }),
           py::arg("scene") = "corridor", py::arg("frames") = 0, py::arg("seed") = 1,
           py::arg("config") = py::none())
      .def("__len__", &VirtualSensor::frame_count)
      .def_property_readonly(
          "sensor", [](const VirtualSensor& v) { return v.sensor(); },
          "A copy of the nominal sensor file (sensor.json).")
      .def_property_readonly(
          "true_sensor", [](const VirtualSensor& v) { return v.true_sensor(); },
          "A copy of the sensor used for rendering.")
      .def_property_readonly("bit_depth", &VirtualSensor::bit_depth, "8 (uint8 frames) or 10-16 (uint16)")
      .def("render", &render, py::arg("k"), "Frame k as a new (height, width) array; GIL released.")
      .def(
          "timestamp_ns",
          [](const VirtualSensor& v, std::size_t k) {
            if (k >= v.frame_count()) throw py::index_error("frame index out of range");
            return v.frame_info(k).device_timestamp_ns;
          },
          py::arg("k"), "Device timestamp of frame k, nanoseconds.")
      .def(
          "base_pose",
          [](const VirtualSensor& v, std::size_t k) -> Eigen::Matrix4d { return v.base_pose(k).matrix(); },
          py::arg("k"), "True T_world_base of frame k (4 x 4).")
      .def("ray_truth", &ray_truth_arrays, py::arg("k"),
           "{hit: bool, range: m, radius: pixels} arrays over every ray of frame k (NaN where no hit).")
      .def(
          "odometry", [](const VirtualSensor& v) { return odometry_rows(v.odometry()); },
          "(N, 8) odometry rows timestamp_ns, x, y, z, qw, qx, qy, qz (empty for static scenes).")
      .def(
          "truth",
          [](const VirtualSensor& v) { return py::module_::import("json").attr("loads")(v.truth_json()); },
          "The truth.json document as a dict.")
      .def(
          "scene_truth", [](const VirtualSensor& v) { return SceneTruth::parse(v.truth_json(), "truth"); },
          "The ground truth as a SceneTruth (distances to the scene).");

  m.def(
      "simulate",
      [](const std::string& scene, int frames, std::uint64_t seed, const py::object& config) {
        VirtualSensor vs(make_config(scene, frames, seed, config));
        py::list images;
        for (std::size_t k = 0; k < vs.frame_count(); ++k) images.append(render(vs, k));
        py::dict out;
        out["frames"] = images;
        out["timestamps_ns"] = py::cast([&] {
          std::vector<std::int64_t> t;
          for (std::size_t k = 0; k < vs.frame_count(); ++k)
            t.push_back(vs.frame_info(k).device_timestamp_ns);
          return t;
        }());
        out["sensor"] = vs.sensor();
        out["truth"] = py::module_::import("json").attr("loads")(vs.truth_json());
        return out;
      },
      py::arg("scene") = "corridor", py::arg("frames") = 0, py::arg("seed") = 1,
      py::arg("config") = py::none(),
      R"(Renders a whole simulated acquisition: {"frames": [numpy images], "timestamps_ns",
"sensor": SensorConfig (nominal), "truth": truth.json as a dict}.)");

  truth
      .def_static("load", &SceneTruth::load, py::arg("path"),
                  "Reads a truth.json (simulate writes one into each dataset). Raises IoError when it "
                  "cannot be read, FormatError (naming the file) when it is malformed.")
      .def_static("parse", &SceneTruth::parse, py::arg("text"), py::arg("source") = "<string>",
                  "A truth.json given as text (json.dumps(VirtualSensor.truth()), say); `source` names it in "
                  "the FormatError a malformed one raises.")
      .def_property_readonly("scene_type", &SceneTruth::scene_type,
                             "the scene's name (one of omniprof.scenes)")
      .def_property_readonly(
          "sensor", [](const SceneTruth& t) { return t.sensor(); }, "A copy of the true sensor.")
      .def_property_readonly(
          "nominal_sensor", [](const SceneTruth& t) { return t.nominal_sensor(); },
          "A copy of the dataset's sensor file.")
      .def(
          "distance",
          [](const SceneTruth& t, const py::object& points, std::optional<std::size_t> frame) {
            const DoubleArray in = require_rows(points, 3, "points");
            py::array_t<double> out(in.shape(0));
            auto r = in.unchecked<2>();
            for (py::ssize_t i = 0; i < in.shape(0); ++i) {
              const Eigen::Vector3d p(r(i, 0), r(i, 1), r(i, 2));
              out.mutable_data()[i] = frame ? t.distance(p, *frame) : t.distance(p);
            }
            return out;
          },
          py::arg("points"), py::arg("frame") = py::none(),
          "Distance (m) of (N, 3) world points to the scene's nearest surface (of `frame` for moving "
          "targets).");
}

}  // namespace omniprof::python
