// SPDX-License-Identifier: BSD-3-Clause
// omniprof.Instrument: the Instrument of `omniprof capture` (docs/capture.md), composed
// from a source URI, laser URIs, an odometry URI and the sensor file. capture() releases
// the GIL; Ctrl-C (or an exception from the progress callback) stops it cleanly.
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "omniprof/acquisition/acquisition_options.hpp"
#include "omniprof/acquisition/instrument.hpp"
#include "omniprof/core/image_format.hpp"
#include "omniprof/laser/laser_group_switch.hpp"
#include "omniprof/odometry/odometry_pose_feed.hpp"

namespace omniprof::python {
namespace {

struct InstrumentArgs {
  std::string source;
  std::vector<std::string> lasers;
  std::optional<std::string> odometry;
  std::optional<std::filesystem::path> sensor;
  std::map<std::string, std::string> options;
  int odometry_latency_ms = 100;
};

SourceHolder<Instrument> make_instrument(const InstrumentArgs& a) {
  const py::gil_scoped_release release;  // opening a camera or a laser takes a while
  std::unique_ptr<FrameSource> source = open_capture_source(a.source, a.sensor.value_or(""), a.options);
  std::unique_ptr<LaserSwitch> lasers;
  if (!a.lasers.empty()) lasers = std::make_unique<LaserGroupSwitch>(a.lasers, source.get());
  std::unique_ptr<PoseFeed> odometry;
  if (a.odometry)
    odometry =
        std::make_unique<OdometryPoseFeed>(*a.odometry, std::chrono::milliseconds(a.odometry_latency_ms));
  return SourceHolder<Instrument>(new Instrument(std::move(source), std::move(lasers), std::move(odometry)));
}

py::object health_dict(const InstrumentHealth& h) {
  return py::module_::import("json").attr("loads")(health_json(h));
}

/// The capture of one call: the Python side of its callbacks, which run on the capturing
/// thread (this one) with the GIL released around them.
class PythonCapture {
 public:
  PythonCapture(Instrument& instrument, py::object progress)
      : instrument_(instrument), progress_(std::move(progress)) {}

  InstrumentHealth run(InstrumentOptions options) {
    options.progress = [this](const InstrumentHealth& h) { on_progress(h); };
    options.warning = [this](const std::string& message) { on_warning(message); };
    InstrumentHealth health;
    {
      const py::gil_scoped_release release;
      health = instrument_.capture(options);
    }
    if (pending_) throw *pending_;  // the dataset is complete; now the interrupt or the callback's error
    return health;
  }

 private:
  void on_progress(const InstrumentHealth& h) {
    const py::gil_scoped_acquire gil;
    if (pending_) return;
    try {
      if (!progress_.is_none()) progress_(health_dict(h));
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C
    } catch (py::error_already_set& e) {
      stop(e);
    }
  }
  void on_warning(const std::string& message) {
    const py::gil_scoped_acquire gil;
    if (pending_) return;
    if (PyErr_WarnEx(PyExc_RuntimeWarning, message.c_str(), 1) != 0) {
      py::error_already_set e;  // warnings turned into errors
      stop(e);
    }
  }
  void stop(py::error_already_set& e) {
    instrument_.request_stop(e.matches(PyExc_KeyboardInterrupt) ? "KeyboardInterrupt" : "Python exception");
    pending_ = std::move(e);
  }

  Instrument& instrument_;
  py::object progress_;
  std::optional<py::error_already_set> pending_;
};

struct CaptureArgs {
  std::filesystem::path output;
  std::uint64_t frames = 0;
  double duration = 0;
  std::optional<std::filesystem::path> cloud;
  bool overwrite = false;
  std::string format = "raw";
  bool extract = true;
  double lost_timeout = 30;
  std::string exposure = "off";
  std::optional<double> exposure_target;
  std::optional<std::pair<double, double>> exposure_range;
};

InstrumentOptions capture_options(const CaptureArgs& a) {
  InstrumentOptions o;
  o.capture.output = a.output;
  o.capture.max_frames = a.frames;
  o.capture.max_duration_s = a.duration;
  o.capture.cloud = a.cloud;
  o.capture.overwrite = a.overwrite;
  o.capture.format = parse_image_format(a.format);
  o.capture.extract = a.extract;
  o.capture.max_lost_s = a.lost_timeout;
  ExposureControlConfig& e = o.capture.exposure;
  e.mode = parse_exposure_mode(a.exposure);
  if (a.exposure_target) e.target = *a.exposure_target;
  if (a.exposure_range) std::tie(e.min_us, e.max_us) = *a.exposure_range;
  validate(e);
  return o;
}

}  // namespace

void ReleaseGilDelete::operator()(Instrument* instrument) const noexcept {
  if (PyGILState_Check() == 0) {
    delete instrument;
    return;
  }
  const py::gil_scoped_release release;
  delete instrument;
}

void bind_instrument(py::module_& m) {
  py::class_<Instrument, SourceHolder<Instrument>>(
      m, "Instrument", R"(The profilometer as one object, as `omniprof capture` drives it.

A frame source ("aravis:ADDRESS?...", "sim:SCENE?...", "replay:DATASET"), the lasers
switched on only while acquiring (`lasers`: URIs as for `capture --laser`), live odometry
each frame is matched to (`odometry`: a URI as for `capture --odometry`) and the sensor
file (`sensor`: a sensor file with an optional "acquisition" object, as `capture --config`).
`options` adds source settings like `capture --set`.)")
      .def(py::init([](const std::string& source, const std::vector<std::string>& lasers,
                       const std::optional<std::string>& odometry,
                       const std::optional<std::filesystem::path>& sensor,
                       const std::map<std::string, std::string>& options, int odometry_latency_ms) {
             return make_instrument({source, lasers, odometry, sensor, options, odometry_latency_ms});
           }),
           py::arg("source"), py::kw_only(), py::arg("lasers") = std::vector<std::string>{},
           py::arg("odometry") = py::none(), py::arg("sensor") = py::none(),
           py::arg("options") = std::map<std::string, std::string>{}, py::arg("odometry_latency_ms") = 100)
      .def(
          "capture",
          [](Instrument& self, const std::filesystem::path& output, std::uint64_t frames, double duration,
             const std::optional<std::filesystem::path>& cloud, bool overwrite, const std::string& format,
             bool extract, double lost_timeout, const std::string& exposure,
             std::optional<double> exposure_target, std::optional<std::pair<double, double>> exposure_range,
             py::object progress) {
            const InstrumentOptions options =
                capture_options({output, frames, duration, cloud, overwrite, format, extract, lost_timeout,
                                 exposure, exposure_target, exposure_range});
            return health_dict(PythonCapture(self, std::move(progress)).run(options));
          },
          py::arg("output"), py::kw_only(), py::arg("frames") = 0, py::arg("duration") = 0.0,
          py::arg("cloud") = py::none(), py::arg("overwrite") = false, py::arg("format") = "raw",
          py::arg("extract") = true, py::arg("lost_timeout") = 30.0, py::arg("exposure") = "off",
          py::arg("exposure_target") = py::none(), py::arg("exposure_range") = py::none(),
          py::arg("progress") = py::none(),
          R"(Records a dataset into `output` (frames, frames.csv, sensor.json, lasers.json,
frame_poses.csv, odometry.csv), extracting live and writing `cloud` if given, until
`frames`, `duration` seconds, the end of the source or stop(). `exposure` "auto" or
"multiple" controls the exposure (`exposure_target`, `exposure_range` = (MIN, MAX) in
microseconds; docs/capture.md, "Exposure control"), as `capture --exposure`. Returns the health report,
the object `omniprof capture --json` prints. `progress(report)` is called every second.
Ctrl-C switches the lasers off, ends the capture with a complete dataset, then raises
KeyboardInterrupt; so does an exception from `progress`, which is then raised.)")
      .def(
          "stop", [](Instrument& self) { self.request_stop("stop()"); },
          "Ends a capture running in another thread (lasers off at once); safe from any thread.")
      .def_property_readonly(
          "source", [](Instrument& self) { return self.source().describe(); },
          "The frame source's description.")
      .def_property_readonly(
          "sensor", [](Instrument& self) { return self.source().sensor(); },
          "A copy of the source's sensor file.")
      .def("__repr__", [](Instrument& self) { return "<Instrument " + self.source().describe() + ">"; });
}

}  // namespace omniprof::python
