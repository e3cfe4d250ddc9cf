// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One bind function per area; module.cpp calls them in order.
#include <pybind11/pybind11.h>

#include <memory>

namespace omniprof {
class FrameSource;
class Instrument;
}  // namespace omniprof

namespace omniprof::python {

namespace py = pybind11;

/// Deletes a source (or the Instrument holding one) with the GIL released: closing a camera
/// that has vanished waits out its control timeouts (seconds), which must not stop every
/// Python thread.
struct ReleaseGilDelete {
  void operator()(FrameSource* source) const noexcept;
  void operator()(Instrument* instrument) const noexcept;
};
/// The holder of every Source class and of the Instrument.
template <typename T>
using SourceHolder = std::unique_ptr<T, ReleaseGilDelete>;

void bind_errors(py::module_& m);
void bind_sensor(py::module_& m);
void bind_design(py::module_& m);
void bind_sources(py::module_& m);
void bind_dataset(py::module_& m);
void bind_cloud(py::module_& m);
void bind_extraction(py::module_& m);
void bind_simulation(py::module_& m);
void bind_calibration(py::module_& m);
void bind_refine(py::module_& m);
void bind_mount(py::module_& m);
void bind_process(py::module_& m);
void bind_instrument(py::module_& m);

}  // namespace omniprof::python
