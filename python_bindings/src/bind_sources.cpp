// SPDX-License-Identifier: BSD-3-Clause
// Frames and FrameSources: the URI-opened sources as iterators and context managers.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "bindings.hpp"
#include "numpy_util.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/frame_source.hpp"
#include "omniprof/io/dataset_reader.hpp"

namespace omniprof::python {
namespace {

py::dict info_dict(const FrameInfo& i) {
  py::dict d;
  d["index"] = i.index;
  d["device_timestamp_ns"] = i.device_timestamp_ns;
  d["host_timestamp_ns"] = i.host_timestamp_ns;
  d["status"] = i.status == FrameStatus::Ok ? "ok" : "incomplete";
  d["exposure_us"] = i.exposure_us;
  d["gain_db"] = i.gain_db;
  return d;
}

// Waits with the GIL released; Lost becomes DeviceLostError (the source keeps
// reconnecting, so calling again resumes).
std::optional<FetchResult> fetch(FrameSource& source, double timeout_s) {
  FetchResult result;
  {
    py::gil_scoped_release release;
    result = source.next(std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000)));
  }
  if (result.status == FetchStatus::Lost) {
    throw DeviceLostError(source.describe() + ": device lost; the source is reconnecting");
  }
  // The end of a finite source is not a timeout: a live loop must tell them apart.
  if (result.status == FetchStatus::EndOfStream) throw py::stop_iteration();
  if (result.status != FetchStatus::Frame) return std::nullopt;
  return result;
}

}  // namespace

void ReleaseGilDelete::operator()(FrameSource* source) const noexcept {
  if (PyGILState_Check() == 0) {
    delete source;
    return;
  }
  py::gil_scoped_release release;
  delete source;
}

void bind_sources(py::module_& m) {
  py::class_<Frame, std::unique_ptr<Frame>>(m, "Frame", R"(One camera frame.

`image` is a read-only numpy view of the pixels (no copy); it keeps the frame, and
the frame keeps its source, alive.)")
      .def_property_readonly(
          "image", [](py::object self) { return view_array(self.cast<Frame&>().view(), self); },
          "(height, width) uint8, or uint16 for deeper formats; read-only, no copy")
      .def_property_readonly(
          "index", [](const Frame& f) { return f.info().index; }, "frame index of the source")
      .def_property_readonly(
          "device_timestamp_ns", [](const Frame& f) { return f.info().device_timestamp_ns; },
          "the camera's timestamp, nanoseconds")
      .def_property_readonly(
          "host_timestamp_ns", [](const Frame& f) { return f.info().host_timestamp_ns; },
          "host CLOCK_MONOTONIC at arrival, nanoseconds")
      .def_property_readonly(
          "exposure_us", [](const Frame& f) { return f.info().exposure_us; },
          "exposure the frame was taken with, microseconds (0: unknown)")
      .def_property_readonly(
          "gain_db", [](const Frame& f) { return f.info().gain_db; }, "gain it was taken with, dB")
      .def_property_readonly(
          "bit_depth", [](const Frame& f) { return f.view().bit_depth; }, "significant bits of a pixel")
      .def_property_readonly(
          "info", [](const Frame& f) { return info_dict(f.info()); },
          "{index, device_timestamp_ns, host_timestamp_ns, status: 'ok' or 'incomplete', exposure_us, "
          "gain_db}")
      .def("__repr__", [](const Frame& f) {
        return "<Frame " + std::to_string(f.info().index) + " " + std::to_string(f.view().width) + "x" +
               std::to_string(f.view().height) + ">";
      });

  py::class_<FrameSource, SourceHolder<FrameSource>>(
      m, "Source", R"(A pull-based frame source opened by URI: `replay:DATASET`,
`sim:SCENE?...`, `aravis:ADDRESS`.

Iterate it (`for frame in source`) or call next(timeout). As a context manager it
starts acquisition on entry and stops it on exit. Blocking waits release the GIL.)")
      .def_property_readonly(
          "sensor", [](const FrameSource& s) { return s.sensor(); },
          "A copy of the sensor file of this source.")
      .def(
          "start",
          [](FrameSource& s) {
            py::gil_scoped_release release;
            s.start();
          },
          "Starts acquisition (a camera's AcquisitionStart).")
      .def(
          "stop",
          [](FrameSource& s) {
            py::gil_scoped_release release;
            s.stop();
          },
          "Stops acquisition; frames already received can still be fetched.")
      .def(
          "next",
          [](FrameSource& s, double timeout) -> std::unique_ptr<Frame> {
            auto r = fetch(s, timeout);
            if (!r) return nullptr;
            return std::make_unique<Frame>(std::move(r->frame));
          },
          py::arg("timeout") = 1.0, py::keep_alive<0, 1>(),
          "The next frame, or None when none arrived within `timeout` seconds; raises StopIteration\n"
          "at the end of a finite source (replay:, sim: with a frame count), as next(source) does.")
      .def(
          "counters",
          [](const FrameSource& s) {
            const auto c = s.counters();
            py::dict d;
            d["completed"] = c.completed;
            d["incomplete"] = c.incomplete;
            d["missing_packets"] = c.missing_packets;
            d["underruns"] = c.underruns;
            d["dropped"] = c.dropped;
            d["reconnects"] = c.reconnects;
            return d;
          },
          "{completed, incomplete, missing_packets, underruns, dropped, reconnects} since opening.")
      .def(
          "set_exposure",
          [](FrameSource& s, double exposure_us, double gain_db) {
            ExposureActuator* actuator = s.exposure_actuator();
            if (actuator == nullptr) throw ConfigError("exposure", s.describe() + " has a fixed exposure");
            py::gil_scoped_release release;
            const ExposureSetting accepted = actuator->apply_exposure({exposure_us, gain_db});
            return std::pair(accepted.exposure_us, accepted.gain_db);
          },
          py::arg("exposure_us"), py::arg("gain_db") = 0.0,
          "Sets exposure (us) and gain (dB) for the frames that follow; returns (exposure_us, gain_db) "
          "as the source accepted them. ConfigError for a source with a fixed exposure (a replay).")
      .def_property_readonly(
          "exposure_limits",
          [](FrameSource& s) -> py::object {
            ExposureActuator* actuator = s.exposure_actuator();
            if (actuator == nullptr) return py::none();
            const ExposureLimits l = actuator->exposure_limits();
            py::dict d;
            d["min_us"] = l.min_us;
            d["max_us"] = l.max_us;
            d["min_gain_db"] = l.min_gain_db;
            d["max_gain_db"] = l.max_gain_db;
            return d;
          },
          "{min_us, max_us, min_gain_db, max_gain_db} (max_us within the frame period), or None for a fixed "
          "exposure.")
      .def("__repr__", [](const FrameSource& s) { return "<Source " + s.describe() + ">"; })
      .def(
          "__enter__",
          [](FrameSource& s) -> FrameSource& {
            py::gil_scoped_release release;
            s.start();
            return s;
          },
          py::return_value_policy::reference)
      .def("__exit__",
           [](FrameSource& s, const py::args&) {
             py::gil_scoped_release release;
             s.stop();
           })
      .def(
          "__iter__",
          [](FrameSource& s) -> FrameSource& {
            py::gil_scoped_release release;
            s.start();
            return s;
          },
          py::return_value_policy::reference)
      .def(
          "__next__",
          [](FrameSource& s) {
            while (true) {
              FetchResult result;
              {
                py::gil_scoped_release release;
                result = s.next(std::chrono::milliseconds(200));
              }
              if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C while waiting
              switch (result.status) {
                case FetchStatus::Frame:
                  return std::make_unique<Frame>(std::move(result.frame));
                case FetchStatus::EndOfStream:
                  throw py::stop_iteration();
                case FetchStatus::Lost:
                  throw DeviceLostError(s.describe() + ": device lost; the source is reconnecting");
                case FetchStatus::Timeout:
                  break;
              }
            }
          },
          py::keep_alive<0, 1>());

  m.def(
      "open",
      [](const std::string& uri, const std::map<std::string, std::string>& options) {
        // A bare folder is a dataset to replay.
        const bool bare_dir = uri.find(':') == std::string::npos && std::filesystem::is_directory(uri);
        return SourceHolder<FrameSource>(open_source(bare_dir ? "replay:" + uri : uri, options).release());
      },
      py::arg("uri"), py::arg("options") = std::map<std::string, std::string>{},
      R"(Opens a frame source: "replay:DATASET" (or just a dataset folder), "sim:SCENE?key=value",
"aravis:ADDRESS?key=value" (a GigE Vision or USB3 Vision camera; keys as for `omniprof capture`,
docs/capture.md). `options` adds key=value settings like the URI's query. Settings the camera
refuses raise ConfigError whose `key` names the GenICam feature; a camera that cannot be opened
raises DeviceError.)");
  // The C++ name, for scripts ported from an integration.
  m.attr("open_source") = m.attr("open");
}

}  // namespace omniprof::python
