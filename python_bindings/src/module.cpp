// SPDX-License-Identifier: BSD-3-Clause
#include "bindings.hpp"
#include "omniprof/aravis/aravis_source.hpp"
#include "omniprof/aravis/camera_line_laser.hpp"
#include "omniprof/io/dataset_reader.hpp"
#include "omniprof/sim/sim_source.hpp"
#include "omniprof/version.hpp"

PYBIND11_MODULE(_omniprof, m) {
  m.doc() =
      "OmniProf: sensor model, extraction, reconstruction and I/O for the catadioptric laser "
      "profilometer. Units are SI (metres) unless a name says pixels.";
  m.attr("__version__") = omniprof::version_string;
  omniprof::python::bind_errors(m);
  omniprof::python::bind_sensor(m);
  omniprof::python::bind_design(m);
  omniprof::python::bind_sources(m);
  omniprof::python::bind_dataset(m);
  omniprof::python::bind_cloud(m);
  omniprof::python::bind_extraction(m);
  omniprof::python::bind_simulation(m);
  omniprof::python::bind_calibration(m);
  omniprof::python::bind_refine(m);  // before process(), whose signature names RefinerOptions
  omniprof::python::bind_mount(m);
  omniprof::python::bind_process(m);
  omniprof::python::bind_instrument(m);
  omniprof::register_aravis_source();
  omniprof::register_camera_line_laser();
  omniprof::register_replay_source();
  omniprof::register_sim_source();
}
