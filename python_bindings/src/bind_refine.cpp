// SPDX-License-Identifier: BSD-3-Clause
// Trajectory refinement (docs/reconstruction.md): its options and the SDK class on arrays;
// `process(..., refine=True)` in bind_process.cpp runs it inside the pipeline.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "keyword_init.hpp"
#include "omniprof/calibration/refined_process.hpp"
#include "omniprof/calibration/trajectory_refiner.hpp"
#include "omniprof/core/errors.hpp"
#include "profile_arrays.hpp"

namespace omniprof::python {
namespace {

void bind_refiner_options(py::module_& m) {
  py::class_<RefinerOptions>(m, "RefinerOptions",
                             "Settings of TrajectoryRefiner and process(refine=True); **fields "
                             "(docs/reconstruction.md).")
      .def(py::init(&from_kwargs<RefinerOptions>))
      .def_readwrite("window_frames", &RefinerOptions::window_frames, "profiles solved together")
      .def_readwrite("knot_spacing", &RefinerOptions::knot_spacing, "profiles between knots")
      .def_readwrite("neighbour_frames", &RefinerOptions::neighbour_frames,
                     "profiles on either side whose points build the surfaces")
      .def_readwrite("passes", &RefinerOptions::passes)
      .def_readwrite("rounds", &RefinerOptions::rounds)
      .def_readwrite("max_iterations", &RefinerOptions::max_iterations)
      .def_readwrite("search_radius", &RefinerOptions::search_radius, "metres")
      .def_readwrite("planarity", &RefinerOptions::planarity)
      .def_readwrite("max_distance", &RefinerOptions::max_distance, "metres")
      .def_readwrite("point_sigma", &RefinerOptions::point_sigma, "metres")
      .def_readwrite("loss_scale", &RefinerOptions::loss_scale, "point sigmas")
      .def_readwrite("jitter_position", &RefinerOptions::jitter_position, "metres, 1 sigma")
      .def_readwrite("jitter_rotation_deg", &RefinerOptions::jitter_rotation_deg)
      .def_readwrite("drift_position", &RefinerOptions::drift_position, "metres per metre")
      .def_readwrite("drift_rotation_deg", &RefinerOptions::drift_rotation_deg, "degrees per metre")
      .def_readwrite("lever", &RefinerOptions::lever, "metres")
      .def_readwrite("degeneracy_ratio", &RefinerOptions::degeneracy_ratio)
      .def_readwrite("knot_degeneracy_ratio", &RefinerOptions::knot_degeneracy_ratio)
      .def_readwrite("significance", &RefinerOptions::significance)
      .def_readwrite("straight_walls", &RefinerOptions::straight_walls,
                     "walls straight along each straight stretch: the heading-rate bias is removed first")
      .def_readwrite("threads", &RefinerOptions::threads);
}

}  // namespace

void bind_refine(py::module_& m) {
  bind_refiner_options(m);
  py::class_<TrajectoryRefiner>(m, "TrajectoryRefiner",
                                R"(Corrects a drive's odometry by registering its profiles.

TrajectoryRefiner(base_sensor, options=RefinerOptions()): base_sensor is T_base_sensor (4 x 4);
bad options raise ConfigError naming the key.)")
      .def(py::init([](const Eigen::Matrix4d& base_sensor, const RefinerOptions& options) {
             return TrajectoryRefiner(isometry(base_sensor), options);
           }),
           py::arg("base_sensor"), py::arg("options") = RefinerOptions())
      .def(
          "refine",
          [](const TrajectoryRefiner& refiner, const std::vector<Eigen::Matrix4d>& world_base,
             const std::vector<FloatArray>& points, const std::vector<std::int64_t>& timestamps_ns) {
            const auto profiles = scan_profiles(world_base, points, timestamps_ns);
            RefinerReport report;
            std::atomic<bool> stop{false};
            RefinerOptions options = refiner.options();
            options.stop = &stop;
            const TrajectoryRefiner run(refiner.base_sensor(), options);
            const auto refined = run_interruptible(stop, [&] { return run.refine(profiles, &report); });
            std::vector<Eigen::Matrix4d> out;
            for (const auto& t : refined) out.push_back(t.matrix());
            return py::make_tuple(out,
                                  py::module_::import("json").attr("loads")(refiner_report_json(report)));
          },
          py::arg("world_base"), py::arg("points"), py::arg("timestamps_ns"),
          "Profiles in time order: odometry T_world_base (4 x 4) each, its sensor-frame points ((N, 3)) and "
          "time -> (refined T_world_base list, report dict as process --json's `refinement`). The GIL is "
          "released; Ctrl-C raises KeyboardInterrupt within a correspondence search.");
}

}  // namespace omniprof::python
