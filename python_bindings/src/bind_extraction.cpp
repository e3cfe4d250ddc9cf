// SPDX-License-Identifier: BSD-3-Clause
// Radial peak extraction on numpy images, with the GIL released while it runs.
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "keyword_init.hpp"
#include "numpy_util.hpp"
#include "omniprof/core/extractor.hpp"

namespace omniprof::python {

py::array_t<Peak> peaks_array(const Profile& p);

void bind_extraction(py::module_& m) {
  py::class_<ExtractorOptions>(
      m, "ExtractorOptions",
      "Tuning of the radial peak extractor; ExtractorOptions(**fields) sets any of them.")
      .def(py::init(&from_kwargs<ExtractorOptions>))
      .def_property(
          "selection", [](const ExtractorOptions& o) { return peak_selection_name(o.selection); },
          [](ExtractorOptions& o, const std::string& s) { o.selection = parse_peak_selection(s); },
          "which peak a ray reports: 'strongest', 'nearest', 'farthest' or 'continuity'")
      .def_readwrite("max_width", &ExtractorOptions::max_width, "pixels: cap on the centre-of-mass window")
      .def_readwrite("noise_sigma", &ExtractorOptions::noise_sigma, "grey levels, drives the peaks' sigma")
      .def_readwrite("min_separation", &ExtractorOptions::min_separation,
                     "below-threshold samples that split two peaks on one ray")
      .def_readwrite("background_samples", &ExtractorOptions::background_samples,
                     "samples each side of the window that set the local background");

  py::class_<Extractor>(m, "Extractor", R"(Radial laser-peak extractor (paper Section 3.4).

Extractor(sensor, options=None) precomputes the ray geometry of `sensor` (a
SensorConfig: image size, mirror centre, fan, extraction.rays/threshold/r_min/r_max
in pixels and grey levels).

extract(image, index=0, timestamp_ns=0, bit_depth=0) takes a 2-D uint8 or uint16
numpy array of the sensor's size (any row stride; a view is read in place, without
a copy) and returns a Profile whose `peaks` is a structured array: ray (index i,
angle 2 pi i / N), radius (pixels from the mirror centre, subpixel), intensity and
sum (grey levels above the local background), width (pixels), sigma (1-sigma of
radius, pixels), saturated, ambiguous. bit_depth gives the significant bits of a
uint16 image (default: the sensor's camera.bit_depth, else 16). The GIL is released
while extracting, so threads sharing one Extractor run in parallel.)")
      .def(py::init([](const SensorConfig& sensor, std::optional<ExtractorOptions> options) {
             return std::make_unique<Extractor>(sensor, options.value_or(ExtractorOptions{}));
           }),
           py::arg("sensor"), py::arg("options") = py::none())
      .def_property_readonly(
          "sensor", [](const Extractor& e) { return e.sensor(); }, "a copy of the sensor file")
      .def_property_readonly(
          "fan_rays", [](const Extractor& e) { return py::array(py::cast(e.fan_rays())); },
          "Indices of the rays inside the laser fan.")
      .def(
          "extract",
          [](const Extractor& e, const py::array& image, std::uint64_t index, std::int64_t timestamp_ns,
             int bit_depth) {
            py::array scratch;
            const FrameView view =
                image_view(image, bit_depth ? bit_depth : e.sensor().camera.bit_depth, scratch);
            FrameInfo info;
            info.index = index;
            info.device_timestamp_ns = timestamp_ns;
            Profile profile;
            {
              py::gil_scoped_release release;
              e.extract(view, info, profile);
            }
            return profile;
          },
          py::arg("image"), py::arg("index") = 0, py::arg("timestamp_ns") = 0, py::arg("bit_depth") = 0,
          "The Profile of one image (see the class help for the peaks' fields and units); index and "
          "timestamp_ns (ns) label it.")
      .def(
          "extract_frame",
          [](const Extractor& e, const Frame& frame) {
            Profile profile;
            py::gil_scoped_release release;
            e.extract(frame.view(), frame.info(), profile);
            return profile;
          },
          py::arg("frame"), "Extracts a Frame from a Source, keeping its index and timestamps.");
}

}  // namespace omniprof::python
