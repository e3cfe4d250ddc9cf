cmake_minimum_required(VERSION 3.25)
project(OmniProf VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Driver and SDK for a catadioptric laser profilometer")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(OMNIPROF_BUILD_TESTS "Build the unit and integration tests" ON)
option(OMNIPROF_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(OMNIPROF_BUILD_PYTHON "Build the pybind11 module" ON)
option(OMNIPROF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(OmniProfTarget)

find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)
find_package(Ceres REQUIRED)
find_package(Boost 1.74 REQUIRED)

add_subdirectory(sdk)
add_subdirectory(calibration)
add_subdirectory(drivers)
add_subdirectory(apps)
if(OMNIPROF_BUILD_PYTHON)
  add_subdirectory(python_bindings)
endif()

if(OMNIPROF_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(OMNIPROF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- installation: package config, version file, pkg-config -------------------
set(OMNIPROF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/OmniProf)
install(EXPORT OmniProfTargets NAMESPACE omniprof:: DESTINATION ${OMNIPROF_CMAKE_DIR})
configure_package_config_file(cmake/OmniProfConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/OmniProfConfig.cmake INSTALL_DESTINATION ${OMNIPROF_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/OmniProfConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/OmniProfConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/OmniProfConfigVersion.cmake
        DESTINATION ${OMNIPROF_CMAKE_DIR})
# Like the CMake package, the .pc file finds its prefix from where it is installed.
file(RELATIVE_PATH OMNIPROF_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" OMNIPROF_PC_TO_PREFIX "${OMNIPROF_PC_TO_PREFIX}")
configure_file(cmake/omniprof.pc.in ${CMAKE_CURRENT_BINARY_DIR}/omniprof.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/omniprof.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
