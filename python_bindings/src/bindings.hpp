#pragma once
// One bind function per area; module.cpp calls them in order.
#include <pybind11/pybind11.h>

namespace omniprof::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_sensor(py::module_& m);
void bind_design(py::module_& m);
void bind_sources(py::module_& m);
void bind_dataset(py::module_& m);
void bind_cloud(py::module_& m);
void bind_extraction(py::module_& m);
void bind_simulation(py::module_& m);
void bind_calibration(py::module_& m);

}  // namespace omniprof::python
