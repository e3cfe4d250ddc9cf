// SPDX-License-Identifier: BSD-3-Clause
// C++ exceptions become a small Python hierarchy rooted at omniprof.Error, with the
// C++ message. ConfigError also derives from ValueError, IoError from OSError.
#include "bindings.hpp"
#include "omniprof/core/errors.hpp"

namespace omniprof::python {

void bind_errors(py::module_& m) {
  static py::exception<Error> base(m, "Error");
  static py::handle config =
      PyErr_NewExceptionWithDoc("omniprof.ConfigError", "An invalid configuration value; `key` names it.",
                                py::make_tuple(base, py::handle(PyExc_ValueError)).release().ptr(), nullptr);
  static py::handle io =
      PyErr_NewExceptionWithDoc("omniprof.IoError", "A file that cannot be read or written.",
                                py::make_tuple(base, py::handle(PyExc_OSError)).release().ptr(), nullptr);
  static py::exception<FormatError> format(m, "FormatError", base.ptr());
  static py::exception<DomainError> domain(m, "DomainError", base.ptr());
  static py::exception<DeviceError> device(m, "DeviceError", base.ptr());
  static py::exception<DeviceLostError> lost(m, "DeviceLostError", device.ptr());
  static py::exception<CalibrationError> calibration(m, "CalibrationError", base.ptr());
  base.attr("__doc__") = "Base of every OmniProf error; the message is the C++ one.";
  format.attr("__doc__") = "A malformed file: the message names the file and the line.";
  domain.attr("__doc__") =
      "A value outside the model's domain (2 a r >= 1: past the mirror's singular radius).";
  device.attr("__doc__") = "A device that cannot be opened or driven (camera, laser, odometry).";
  lost.attr("__doc__") =
      "A device lost mid-acquisition; the source keeps reconnecting, so calling again resumes.";
  calibration.attr("__doc__") =
      "Calibration data that cannot determine the result; the message says what to capture.";
  m.attr("ConfigError") = config;
  m.attr("IoError") = io;

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      py::object error = py::reinterpret_borrow<py::object>(config)(e.what());
      error.attr("key") = e.key();
      PyErr_SetObject(config.ptr(), error.ptr());
    } catch (const IoError& e) {
      PyErr_SetString(io.ptr(), e.what());
    } catch (const DeviceLostError& e) {
      lost(e.what());
    } catch (const DeviceError& e) {
      device(e.what());
    } catch (const FormatError& e) {
      format(e.what());
    } catch (const DomainError& e) {
      domain(e.what());
    } catch (const CalibrationError& e) {
      calibration(e.what());
    } catch (const Error& e) {
      base(e.what());
    }
  });
}

}  // namespace omniprof::python
