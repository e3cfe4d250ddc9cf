# Sanitizer flags; a library passes the link flag on to whatever links it (PUBLIC),
# a program keeps it to itself (PRIVATE).
function(_omniprof_sanitizer_settings target link_scope)
  if(OMNIPROF_SANITIZE)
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

# An installed OmniProf library:
#   omniprof_add_library(NAME omniprof_<x> EXPORT_NAME <x> SOURCES src/...)
# makes the static library NAME with the alias omniprof::<x> (the name it is exported
# under too), the settings above, the public headers of the calling directory's include/
# (installed below CMAKE_INSTALL_INCLUDEDIR), and installs it into the OmniProfTargets export.
# Dependencies stay with the caller's target_link_libraries.
function(omniprof_add_library)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;EXPORT_NAME" "SOURCES")
  if(NOT arg_NAME OR NOT arg_EXPORT_NAME OR NOT arg_SOURCES OR arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "omniprof_add_library(NAME <target> EXPORT_NAME <name> SOURCES <files>...)"
                        " got: ${ARGV}")
  endif()
  add_library(${arg_NAME} STATIC ${arg_SOURCES})
  add_library(omniprof::${arg_EXPORT_NAME} ALIAS ${arg_NAME})
  omniprof_target_settings(${arg_NAME})
  set_target_properties(${arg_NAME} PROPERTIES EXPORT_NAME ${arg_EXPORT_NAME})
  target_include_directories(${arg_NAME} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS ${arg_NAME} EXPORT OmniProfTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/omniprof
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
