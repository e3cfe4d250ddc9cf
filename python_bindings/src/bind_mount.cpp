// SPDX-License-Identifier: BSD-3-Clause
// Mount calibration (docs/reconstruction.md): its options, the SDK class on arrays and
// `calibrate_mount` on a dataset, as `omniprof calibrate mount` runs it.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "keyword_init.hpp"
#include "omniprof/calibration/mount_calibrator.hpp"
#include "omniprof/calibration/mount_dataset.hpp"
#include "omniprof/io/sensor_file.hpp"
#include "profile_arrays.hpp"

namespace omniprof::python {
namespace {

py::dict report(const MountCalibration& c) {
  py::dict d = py::module_::import("json").attr("loads")(mount_calibration_json(c));
  d["base_sensor"] = Eigen::Matrix4d(c.base_sensor.matrix());
  return d;
}

void bind_mount_options(py::module_& m) {
  py::class_<MountCalibrationOptions>(m, "MountCalibrationOptions",
                                      "Settings of MountCalibrator and calibrate_mount; **fields "
                                      "(docs/reconstruction.md).")
      .def(py::init(&from_kwargs<MountCalibrationOptions>))
      .def_readwrite("min_gap", &MountCalibrationOptions::min_gap,
                     "patches only from profiles at least this many indices away")
      .def_readwrite("query_stride", &MountCalibrationOptions::query_stride,
                     "every n-th point is held against a patch")
      .def_readwrite("search_radius", &MountCalibrationOptions::search_radius, "metres")
      .def_readwrite("planarity", &MountCalibrationOptions::planarity)
      .def_readwrite("max_distance", &MountCalibrationOptions::max_distance, "first round's gate, metres")
      .def_readwrite("point_sigma", &MountCalibrationOptions::point_sigma, "metres")
      .def_readwrite("loss_scale", &MountCalibrationOptions::loss_scale, "residual sigmas")
      .def_readwrite("max_rounds", &MountCalibrationOptions::max_rounds)
      .def_readwrite("tolerance", &MountCalibrationOptions::tolerance)
      .def_readwrite("lever", &MountCalibrationOptions::lever, "metres")
      .def_readwrite("degeneracy_ratio", &MountCalibrationOptions::degeneracy_ratio)
      .def_readwrite("threads", &MountCalibrationOptions::threads);
}

py::dict calibrate_dataset(const std::filesystem::path& dataset, std::optional<std::filesystem::path> output,
                           std::optional<std::filesystem::path> sensor,
                           std::optional<std::pair<std::size_t, std::size_t>> frames, int point_stride,
                           int threads, std::optional<MountCalibrationOptions> options) {
  MountDatasetOptions o;
  o.dataset = dataset;
  o.sensor = sensor;
  if (frames) o.frames = FrameRange{frames->first, frames->second};
  o.point_stride = point_stride;
  o.threads = threads;
  if (options) o.calibration = *options;
  std::atomic<bool> stop{false};
  o.stop = &stop;
  const MountDatasetResult r = run_interruptible(stop, [&] { return calibrate_mount_dataset(o); });
  if (output) save_sensor_config(r.sensor, *output);
  py::dict d = report(r.calibration);
  d["frames"] = r.frames;
  d["sensor"] = r.sensor;
  return d;
}

}  // namespace

void bind_mount(py::module_& m) {
  bind_mount_options(m);
  py::class_<MountCalibrator>(m, "MountCalibrator",
                              R"(Estimates T_base_sensor (lever arm, bore-sight) from a drive with turns.

MountCalibrator(options=MountCalibrationOptions()); bad options raise ConfigError naming the key.)")
      .def(py::init<MountCalibrationOptions>(), py::arg("options") = MountCalibrationOptions())
      .def(
          "calibrate",
          [](const MountCalibrator& calibrator, const std::vector<Eigen::Matrix4d>& world_base,
             const std::vector<FloatArray>& points, const std::vector<std::int64_t>& timestamps_ns,
             const Eigen::Matrix4d& start) {
            const auto profiles = scan_profiles(world_base, points, timestamps_ns);
            std::atomic<bool> stop{false};
            MountCalibrationOptions options = calibrator.options();
            options.stop = &stop;
            const MountCalibrator run(options);
            return report(run_interruptible(stop, [&] { return run.calibrate(profiles, isometry(start)); }));
          },
          py::arg("world_base"), py::arg("points"), py::arg("timestamps_ns"), py::arg("start"),
          "Profiles in time order (odometry T_world_base 4 x 4, sensor-frame points (N, 3), time) and the "
          "starting mount (4 x 4) -> the report of `calibrate mount --json` plus `base_sensor` (4 x 4). "
          "CalibrationError when the drive determines nothing. The GIL is released; Ctrl-C raises "
          "KeyboardInterrupt within a round.");
  m.def("calibrate_mount", &calibrate_dataset, py::arg("dataset"), py::arg("output") = py::none(),
        py::arg("sensor") = py::none(), py::arg("frames") = py::none(), py::arg("point_stride") = 8,
        py::arg("threads") = 0, py::arg("options") = py::none(),
        "`omniprof calibrate mount`: the dataset's drive extracted and calibrated (frames=(A, B): frames A "
        "to B - 1); the sensor file with the new mount written to `output` if given. Returns the report "
        "plus `base_sensor`, `frames` and `sensor` (SensorConfig). The GIL is released; Ctrl-C raises "
        "KeyboardInterrupt within a frame or a round and writes nothing.");
}

}  // namespace omniprof::python
