# The `omniprof` Python module, built with Debian's /usr/bin/python3 by default.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the module and its tests")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 CONFIG REQUIRED)

pybind11_add_module(omniprof_python MODULE NO_EXTRAS
  src/module.cpp
  src/bind_errors.cpp
  src/bind_sensor.cpp
  src/bind_design.cpp
  src/bind_sources.cpp
  src/bind_dataset.cpp
  src/odometry_records.cpp
  src/bind_cloud.cpp
  src/bind_extraction.cpp
  src/bind_simulation.cpp
  src/bind_calibration.cpp
  src/bind_process.cpp
  src/bind_refine.cpp
  src/bind_mount.cpp
  src/profile_arrays.cpp
  src/bind_instrument.cpp
)
# A package: the compiled part is omniprof._omniprof, re-exported by omniprof/__init__.py
# beside the pure-Python parts (omniprof.distributed).
set_target_properties(omniprof_python PROPERTIES OUTPUT_NAME _omniprof
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/omniprof)
target_compile_features(omniprof_python PRIVATE cxx_std_20)
target_link_libraries(omniprof_python PRIVATE omniprof::core omniprof::io omniprof::sim omniprof::plot
  omniprof::acquisition omniprof::calibration omniprof::aravis omniprof::laser omniprof::odometry)
if(OMNIPROF_SANITIZE)
  message(FATAL_ERROR "the Python module is not built with sanitizers: pass -DOMNIPROF_BUILD_PYTHON=OFF")
endif()
# The package's Python files and type stubs, copied next to the extension so that
# PYTHONPATH=build/python_bindings imports the same package `cmake --install` installs.
set(OMNIPROF_PYTHON_FILES __init__.py __init__.pyi distributed.py)
foreach(file IN LISTS OMNIPROF_PYTHON_FILES)
  configure_file(omniprof/${file} ${CMAKE_CURRENT_BINARY_DIR}/omniprof/${file} COPYONLY)
endforeach()

# Installed into the interpreter's own package directory under the install prefix.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
    "import sys; v='%d.%d' % sys.version_info[:2]; print('lib/python%s/%s' % (v, 'dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages'))"
  OUTPUT_VARIABLE OMNIPROF_PYTHON_DEFAULT_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
set(OMNIPROF_PYTHON_INSTALL_DIR ${OMNIPROF_PYTHON_DEFAULT_DIR} CACHE STRING
    "Where `cmake --install` puts the omniprof module, relative to the prefix")
install(TARGETS omniprof_python LIBRARY DESTINATION ${OMNIPROF_PYTHON_INSTALL_DIR}/omniprof)
list(TRANSFORM OMNIPROF_PYTHON_FILES PREPEND omniprof/)
install(FILES ${OMNIPROF_PYTHON_FILES} DESTINATION ${OMNIPROF_PYTHON_INSTALL_DIR}/omniprof)

# `omniprof process-many` runs `python3 -m omniprof.distributed` with this package.
target_compile_definitions(omniprof PRIVATE
  OMNIPROF_PYTHON_EXECUTABLE="${Python_EXECUTABLE}"
  OMNIPROF_PYTHON_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  OMNIPROF_PYTHON_INSTALL_DIR="${OMNIPROF_PYTHON_INSTALL_DIR}")
