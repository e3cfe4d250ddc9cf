// SPDX-License-Identifier: BSD-3-Clause
// Sensor design from specifications (paper Section 2.3).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "omniprof/core/design.hpp"
#include "omniprof/core/design_sweep.hpp"

namespace omniprof::python {

void bind_design(py::module_& m) {
  py::class_<Design>(m, "Design", "Result of design(): SI units (metres, 1/m, degrees where named).")
      .def_readonly("curvature", &Design::curvature, "a, 1/m")
      .def_readonly("focal_length", &Design::focal_length, "F, m")
      .def_readonly("baseline", &Design::baseline, "b, m")
      .def_readonly("mirror_diameter", &Design::mirror_diameter, "D_M, m")
      .def_readonly("mirror_depth", &Design::mirror_depth, "rim sag, m")
      .def_readonly("max_range_error", &Design::max_range_error, "eq. 11 at the maximum range, m")
      .def_readonly("max_angle_error_deg", &Design::max_angle_error_deg,
                    "eq. 13 worst case over the fan, degrees")
      .def_readonly("samples_per_profile", &Design::samples_per_profile, "rays inside the fan")
      .def_readonly("profiles_per_second", &Design::profiles_per_second, "the frame rate, when given")
      .def_readonly("samples_per_second", &Design::samples_per_second, "samples_per_profile x frame rate")
      .def_readonly("warnings", &Design::warnings,
                    "what to look at (e.g. a mirror deeper than the lens' depth of field)")
      .def(
          "to_dict",
          [](const Design& d) {
            py::dict out;
            for (const char* key :
                 {"curvature", "focal_length", "baseline", "mirror_diameter", "mirror_depth",
                  "max_range_error", "max_angle_error_deg", "samples_per_profile", "profiles_per_second",
                  "samples_per_second", "warnings"}) {
              out[key] = py::cast(d).attr(key);
            }
            return out;
          },
          "The fields as a dict (the keys of `omniprof design --json`).");

  m.def(
      "design_sweep",
      [](double max_range, double max_error, int width, int height, double pixel_size, double magnification,
         int curvature_steps, int baseline_steps) {
        DesignSpec spec;
        spec.max_range = max_range;
        spec.max_error = max_error;
        spec.width = width;
        spec.height = height;
        spec.pixel_size = pixel_size;
        spec.magnification = magnification;
        SweepOptions options;
        options.curvature_steps = curvature_steps;
        options.baseline_steps = baseline_steps;
        // Ctrl-C ends a long sweep: the GIL is held, so Python's signal check may run.
        options.check_interrupt = [] {
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        };
        const DesignSweep sweep = sweep_design(spec, options);
        py::dict out;
        out["design"] = sweep.design;
        out["curvature"] = py::array(py::cast(sweep.curvature));
        out["baseline"] = py::array(py::cast(sweep.baseline));
        py::array_t<double> grid({sweep.baseline.size(), sweep.curvature.size()});
        std::copy(sweep.max_range_error.begin(), sweep.max_range_error.end(), grid.mutable_data());
        out["max_range_error"] = grid;
        out["theta_deg"] = py::array(py::cast(sweep.theta_deg));
        out["angle_error_deg"] = py::array(py::cast(sweep.angle_error_deg));
        return out;
      },
      py::kw_only(), py::arg("max_range") = 3.0, py::arg("max_error") = 0.01, py::arg("width") = 2320,
      py::arg("height") = 1728, py::arg("pixel_size") = 7e-6, py::arg("magnification") = 0.75,
      py::arg("curvature_steps") = 361, py::arg("baseline_steps") = 331,
      R"(The data of the paper's Figures 5 and 6a as arrays: {"design", "curvature" (1/m),
"baseline" (m), "max_range_error" (m, shape (len(baseline), len(curvature)), NaN where
the laser at max range misses the mirror), "theta_deg", "angle_error_deg"}.)");

  m.def(
      "design",
      [](double max_range, double max_error, int width, int height, double pixel_size, double magnification,
         int rays, double fan_deg, std::optional<double> frame_rate, std::optional<double> depth_of_field) {
        return compute_design({max_range, max_error, width, height, pixel_size, magnification, rays, fan_deg,
                               frame_rate, depth_of_field});
      },
      py::kw_only(), py::arg("max_range") = 3.0, py::arg("max_error") = 0.01, py::arg("width") = 2320,
      py::arg("height") = 1728, py::arg("pixel_size") = 7e-6, py::arg("magnification") = 0.75,
      py::arg("rays") = 2048, py::arg("fan_deg") = 270.0, py::arg("frame_rate") = py::none(),
      py::arg("depth_of_field") = py::none(),
      R"(Mirror curvature and baseline from specifications (paper eqs. 11-15).

max_range, max_error, pixel_size, depth_of_field in metres; width, height in pixels.
Raises ConfigError naming the specification to relax when there is no solution.)");
}

}  // namespace omniprof::python
