// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The constructor of every options and settings type: Settings(**fields).
#include <pybind11/pybind11.h>

#include <memory>

namespace omniprof::python {

namespace py = pybind11;

/// Each keyword sets the attribute of that name; an unknown one is a TypeError naming it.
template <typename T>
std::unique_ptr<T> from_kwargs(const py::kwargs& kwargs) {
  auto out = std::make_unique<T>();
  py::object self = py::cast(out.get(), py::return_value_policy::reference);
  for (const auto& [key, value] : kwargs) {
    if (!py::hasattr(self, key)) {
      throw py::type_error(
          py::str("{}: unknown setting '{}'").format(py::type::of(self).attr("__name__"), key));
    }
    self.attr(key) = value;
  }
  return out;
}

}  // namespace omniprof::python
