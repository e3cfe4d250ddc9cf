// Sensor design from specifications (paper Section 2.3).
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "omniprof/design.hpp"

namespace omniprof::python {

void bind_design(py::module_& m) {
  py::class_<Design>(m, "Design", "Result of design(): SI units (metres, 1/m, degrees where named).")
      .def_readonly("curvature", &Design::curvature, "a, 1/m")
      .def_readonly("focal_length", &Design::focal_length, "F, m")
      .def_readonly("baseline", &Design::baseline, "b, m")
      .def_readonly("mirror_diameter", &Design::mirror_diameter, "D_M, m")
      .def_readonly("mirror_depth", &Design::mirror_depth, "rim sag, m")
      .def_readonly("max_range_error", &Design::max_range_error, "eq. 11 at the maximum range, m")
      .def_readonly("max_angle_error_deg", &Design::max_angle_error_deg)
      .def_readonly("samples_per_profile", &Design::samples_per_profile)
      .def_readonly("profiles_per_second", &Design::profiles_per_second)
      .def_readonly("samples_per_second", &Design::samples_per_second)
      .def_readonly("warnings", &Design::warnings)
      .def("to_dict", [](const Design& d) {
        py::dict out;
        for (const char* key : {"curvature", "focal_length", "baseline", "mirror_diameter", "mirror_depth",
                                "max_range_error", "max_angle_error_deg", "samples_per_profile",
                                "profiles_per_second", "samples_per_second", "warnings"}) {
          out[key] = py::cast(d).attr(key);
        }
        return out;
      });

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
