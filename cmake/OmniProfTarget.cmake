# SPDX-License-Identifier: BSD-3-Clause
# Sanitizer flags; a library passes the link flag on to whatever links it (PUBLIC),
# a program keeps it to itself (PRIVATE).
function(_omniprof_sanitizer_settings target link_scope)
  if(OMNIPROF_FUZZ)
    # The libraries under the fuzzers: coverage for libFuzzer plus the sanitizers; the fuzz
    # targets add the libFuzzer runtime themselves.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} ${link_scope} -fsanitize=address,undefined)
  elseif(OMNIPROF_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} ${link_scope} -fsanitize=address,undefined)
  endif()
endfunction()

# Per-target settings shared by every OmniProf target (no global flags).
function(omniprof_target_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  _omniprof_sanitizer_settings(${target} PUBLIC)
endfunction()

# Test and benchmark programs get the sanitizer flags but not the warning set of the libraries.
function(omniprof_program_settings target)
  target_compile_features(${target} PRIVATE cxx_std_20)
  _omniprof_sanitizer_settings(${target} PRIVATE)
endfunction()

# An installed OmniProf component:
#   omniprof_add_library(NAME omniprof_<x> EXPORT_NAME <x> SOURCES src/...
#                        [COMPONENTS <omniprof components it uses>]
#                        [PACKAGES "<find_dependency arguments>"|pkg:PREFIX=<module>...]
#                        [PKGCONFIG <pkg-config modules>...] [PKGCONFIG_LIBS <flags>...])
# makes the static library NAME with the alias omniprof::<x> (the name it is exported
# under too), the settings above, the public headers of the calling directory's
# include/omniprof/<x>/ (installed below CMAKE_INSTALL_INCLUDEDIR), and installs it as the
# package component <x>: its own export file, the find_dependency() calls of its
# dependencies, and omniprof-<x>.pc. The INTERFACE target NAME_internal adds the
# component's src/ (its internal headers) for the tests. Dependencies stay with the
# caller's target_link_libraries; PACKAGES and PKGCONFIG name them for the consumers.
function(omniprof_add_library)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;EXPORT_NAME"
                        "SOURCES;COMPONENTS;PACKAGES;PKGCONFIG;PKGCONFIG_LIBS")
  if(NOT arg_NAME OR NOT arg_EXPORT_NAME OR NOT arg_SOURCES OR arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "omniprof_add_library(NAME <target> EXPORT_NAME <name> SOURCES <files>...)"
                        " got: ${ARGV}")
  endif()
  set(component ${arg_EXPORT_NAME})
  add_library(${arg_NAME} STATIC ${arg_SOURCES})
  add_library(omniprof::${component} ALIAS ${arg_NAME})
  omniprof_target_settings(${arg_NAME})
  set_target_properties(${arg_NAME} PROPERTIES EXPORT_NAME ${component})
  target_include_directories(${arg_NAME}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  add_library(${arg_NAME}_internal INTERFACE)
  target_include_directories(${arg_NAME}_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${arg_NAME}_internal INTERFACE ${arg_NAME})

  install(TARGETS ${arg_NAME} EXPORT OmniProf_${component} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/omniprof DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT OmniProf_${component} NAMESPACE omniprof:: FILE OmniProf_${component}Targets.cmake
          DESTINATION ${OMNIPROF_CMAKE_DIR})

  set(dependencies "# Generated: what omniprof::${component} needs before its targets load.\n")
  foreach(dep IN LISTS arg_COMPONENTS)
    string(APPEND dependencies "_omniprof_load_component(${dep})\n")
  endforeach()
  foreach(package IN LISTS arg_PACKAGES)
    # "pkg:PREFIX=module" is a pkg-config module imported as PkgConfig::PREFIX.
    if(package MATCHES "^pkg:([A-Z_]+)=(.+)$")
      string(APPEND dependencies "find_dependency(PkgConfig)\n"
             "pkg_check_modules(${CMAKE_MATCH_1} REQUIRED IMPORTED_TARGET ${CMAKE_MATCH_2})\n")
    else()
      string(APPEND dependencies "find_dependency(${package})\n")
    endif()
  endforeach()
  set(dependencies_file ${PROJECT_BINARY_DIR}/OmniProf_${component}Dependencies.cmake)
  file(WRITE ${dependencies_file} "${dependencies}")
  install(FILES ${dependencies_file} DESTINATION ${OMNIPROF_CMAKE_DIR})

  set(OMNIPROF_PC_NAME ${component})
  list(TRANSFORM arg_COMPONENTS PREPEND omniprof- OUTPUT_VARIABLE requires)
  list(APPEND requires ${arg_PKGCONFIG})
  list(JOIN requires " " OMNIPROF_PC_REQUIRES)
  list(JOIN arg_PKGCONFIG_LIBS " " OMNIPROF_PC_EXTRA_LIBS)
  set(OMNIPROF_PC_LIBRARY ${arg_NAME})
  configure_file(${PROJECT_SOURCE_DIR}/cmake/omniprof-component.pc.in
                 ${PROJECT_BINARY_DIR}/pkgconfig/omniprof-${component}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/omniprof-${component}.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  set_property(GLOBAL APPEND PROPERTY OMNIPROF_COMPONENTS ${component})
endfunction()

# A component whose dependency is missing is left out of the build; the summary says so.
function(omniprof_skip_component component reason)
  set_property(GLOBAL APPEND PROPERTY OMNIPROF_SKIPPED_COMPONENTS "${component} (${reason})")
endfunction()
