// SPDX-License-Identifier: BSD-3-Clause
// Sensor files and the triangulation model, vectorised over numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "keyword_init.hpp"
#include "numpy_util.hpp"
#include "omniprof/core/sensor_model.hpp"
#include "omniprof/io/sensor_file.hpp"

namespace omniprof::python {

void bind_sensor(py::module_& m) {
  py::class_<CameraGeometry>(m, "CameraGeometry", "Camera size and pixel pitch; CameraGeometry(**fields).")
      .def(py::init(&from_kwargs<CameraGeometry>))
      .def_readwrite("width", &CameraGeometry::width, "pixels")
      .def_readwrite("height", &CameraGeometry::height, "pixels")
      .def_readwrite("pixel_size", &CameraGeometry::pixel_size, "metres");

  py::class_<ExtractionSettings>(m, "ExtractionSettings",
                                 "The sensor file's `extraction` section; ExtractionSettings(**fields).")
      .def(py::init(&from_kwargs<ExtractionSettings>))
      .def_readwrite("rays", &ExtractionSettings::rays, "radial directions over 360 degrees")
      .def_readwrite("threshold", &ExtractionSettings::threshold, "grey levels of the image's bit depth")
      .def_readwrite("r_min", &ExtractionSettings::r_min, "pixels from the mirror centre")
      .def_readwrite("r_max", &ExtractionSettings::r_max, "pixels from the mirror centre");

  py::class_<SensorConfig>(m, "SensorConfig",
                           "Every parameter of one instrument: the sensor file (docs/formats.md); "
                           "SensorConfig(**fields).")
      .def(py::init(&from_kwargs<SensorConfig>))
      .def_readwrite("camera", &SensorConfig::camera, "width, height (pixels), pixel_size (m)")
      .def_readwrite("magnification", &SensorConfig::magnification, "telecentric lens magnification M")
      .def_readwrite("focal_length", &SensorConfig::focal_length, "mirror focus F, metres")
      .def_readwrite("center", &SensorConfig::center, "mirror centre (cx, cy), pixels")
      .def_readwrite("baseline", &SensorConfig::baseline, "mirror vertex to laser plane b, metres")
      .def_readwrite("fan_start_deg", &SensorConfig::fan_start_deg, "laser fan start, degrees of phi")
      .def_readwrite("fan_end_deg", &SensorConfig::fan_end_deg, "laser fan end, degrees of phi")
      .def_readwrite("extraction", &SensorConfig::extraction,
                     "rays, threshold (grey levels), r_min, r_max (pixels)")
      .def_property(
          "mount", [](const SensorConfig& c) -> Eigen::Matrix4d { return c.mount.matrix(); },
          [](SensorConfig& c, const Eigen::Matrix4d& t) { c.mount.matrix() = t; },
          "T_base_sensor as a 4 x 4 matrix")
      .def_property_readonly("curvature", &SensorConfig::curvature, "a = 1 / 4F, 1/m")
      .def(
          "validate", [](const SensorConfig& c) { validate(c); },
          "Raises ConfigError naming the first bad key.")
      .def(
          "to_json", [](const SensorConfig& c) { return to_json(c); }, "The sensor file as JSON text.")
      .def("__copy__", [](const SensorConfig& c) { return c; })
      .def(
          "__deepcopy__", [](const SensorConfig& c, const py::dict&) { return c; }, py::arg("memo"))
      .def(
          "save", [](const SensorConfig& c, const std::filesystem::path& p) { save_sensor_config(c, p); },
          py::arg("path"), "Writes the sensor file atomically.")
      .def("__repr__", [](const SensorConfig& c) {
        return "<SensorConfig " + std::to_string(c.camera.width) + "x" + std::to_string(c.camera.height) +
               " F=" + std::to_string(c.focal_length * 1e3) + "mm b=" + std::to_string(c.baseline * 1e3) +
               "mm>";
      });

  m.def("load_sensor", &load_sensor_config, py::arg("path"), "Loads sensor.json or sensor.yaml.");
  m.def("parse_sensor", &parse_sensor_config, py::arg("text"), py::arg("source") = "<string>",
        "Parses sensor-file text (JSON or YAML).");
  m.def("default_sensor", &default_sensor_config, py::arg("width") = 2320, py::arg("height") = 1728,
        "The paper's design values for a camera of this size, mirror centred.");

  py::class_<SensorModel>(m, "SensorModel", R"(The parabolic-mirror model (paper eqs. 5, 6, 11-13).

Radii named `r` are metres on the mirror (pixels * p / M); `r_px` are pixels.
Scalars in give floats out and raise DomainError outside 2ar < 1; arrays in
give arrays of the same shape with NaN where a value is outside the domain.)")
      .def(py::init<const SensorConfig&>(), py::arg("config"))
      .def_property_readonly(
          "config", [](const SensorModel& s) { return s.config(); }, "a copy of the sensor file")
      .def_property_readonly("curvature", &SensorModel::curvature, "a, 1/m")
      .def_property_readonly("focal_length", &SensorModel::focal_length, "F, m")
      .def_property_readonly("baseline", &SensorModel::baseline, "b, m")
      .def_property_readonly("effective_pixel", &SensorModel::effective_pixel, "p' = p / M, metres")
      .def_property_readonly("singular_radius", &SensorModel::singular_radius, "1 / 2a, metres")
      .def(
          "range_from_radius",
          [](const SensorModel& s, const py::object& r) {
            return map_values(r, [&](double v) { return s.range_from_radius(v); });
          },
          py::arg("r"), "Eq. 6: range (m) from mirror radius r (m).")
      .def(
          "radius_from_range",
          [](const SensorModel& s, const py::object& rho) {
            return map_values(rho, [&](double v) { return s.radius_from_range(v); });
          },
          py::arg("rho"), "Eq. 5: mirror radius (m) from range (m).")
      .def(
          "range_from_pixel_radius",
          [](const SensorModel& s, const py::object& r_px) {
            return map_values(r_px, [&](double v) { return s.range_from_pixel_radius(v); });
          },
          py::arg("r_px"), "Range (m) from image radius (pixels).")
      .def(
          "pixel_radius_from_range",
          [](const SensorModel& s, const py::object& rho) {
            return map_values(rho, [&](double v) { return s.pixel_radius_from_range(v); });
          },
          py::arg("rho"), "Image radius (pixels) from range (m).")
      .def(
          "range_derivative",
          [](const SensorModel& s, const py::object& r) {
            return map_values(r, [&](double v) { return s.range_derivative(v); });
          },
          py::arg("r"), "d rho / d r (both metres).")
      .def(
          "range_sigma",
          [](const SensorModel& s, const py::object& r_px, double sigma_px) {
            return map_values(r_px, [&](double v) { return s.range_sigma(v, sigma_px); });
          },
          py::arg("r_px"), py::arg("sigma_r_px"), "Range 1-sigma (m) from a radius 1-sigma (pixels).")
      .def(
          "quantization_range_error",
          [](const SensorModel& s, const py::object& r) {
            return map_values(r, [&](double v) { return s.quantization_range_error(v); });
          },
          py::arg("r"), "Eq. 11 at mirror radius r (m).")
      .def(
          "quantization_range_error_at_range",
          [](const SensorModel& s, const py::object& rho) {
            return map_values(rho, [&](double v) { return s.quantization_range_error_at_range(v); });
          },
          py::arg("rho"), "Eqs. 12 and 11 at range rho (m).")
      .def("quantization_angle_error", &SensorModel::quantization_angle_error, py::arg("r"), py::arg("theta"),
           "Eq. 13 (radians) at mirror radius r (m) and angle theta (rad).")
      .def(
          "pixels_to_points",
          [](const SensorModel& s, const py::object& uv) {
            const DoubleArray in = require_rows(uv, 2, "uv");
            const auto n = in.shape(0);
            DoubleArray out({n, py::ssize_t{3}});
            {
              py::gil_scoped_release release;
              const auto* src = reinterpret_cast<const Eigen::Vector2d*>(in.data());
              auto* dst = reinterpret_cast<Eigen::Vector3d*>(out.mutable_data());
              s.pixels_to_points({src, static_cast<std::size_t>(n)}, {dst, static_cast<std::size_t>(n)});
            }
            return out;
          },
          py::arg("uv"),
          "(N, 2) pixels (u, v) -> (N, 3) sensor-frame points (m); NaN rows outside the domain.")
      .def(
          "points_to_pixels",
          [](const SensorModel& s, const py::object& xyz) {
            const DoubleArray in = require_rows(xyz, 3, "points");
            const auto n = in.shape(0);
            DoubleArray out({n, py::ssize_t{2}});
            auto src = in.unchecked<2>();
            auto dst = out.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < n; ++i) {
              const Eigen::Vector2d uv = s.point_to_pixel({src(i, 0), src(i, 1), src(i, 2)});
              dst(i, 0) = uv.x();
              dst(i, 1) = uv.y();
            }
            return out;
          },
          py::arg("points"), "(N, 3) sensor-frame points -> (N, 2) pixels through the mirror focus.")
      .def("ray_angle", &SensorModel::ray_angle, py::arg("i"), "Angle of ray i: 2 pi i / N (radians).")
      .def("in_fan", &SensorModel::in_fan, py::arg("phi"), "True when phi (radians) lies in the laser fan.");
}

}  // namespace omniprof::python
