// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Long C++ work that Ctrl-C can end: it runs on a thread of its own, the GIL released,
// while the calling thread wakes every 0.1 s to run Python's signal handlers.
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <future>
#include <optional>
#include <utility>

namespace omniprof::python {

/// Returns work()'s result. When a signal handler raises (KeyboardInterrupt), `stop` is set
/// for the work to end with Interrupted at its next check, and the Python exception is
/// raised once it has ended (in place of whatever the work ended with); otherwise the
/// work's own exceptions pass through unchanged.
template <class Work>
auto run_interruptible(std::atomic<bool>& stop, Work&& work) {
  namespace py = pybind11;
  std::optional<py::error_already_set> raised;
  auto done = std::async(std::launch::async, std::forward<Work>(work));
  {
    const py::gil_scoped_release release;
    while (done.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
      const py::gil_scoped_acquire gil;
      if (!raised && PyErr_CheckSignals() != 0) {
        raised.emplace();
        stop.store(true);
      }
    }
  }
  if (!raised) return done.get();
  try {
    (void)done.get();
  } catch (...) {  // Interrupted, or whatever else ended the work meanwhile: Ctrl-C was pressed
  }
  throw std::move(*raised);
}

}  // namespace omniprof::python
