# SPDX-License-Identifier: BSD-3-Clause
# Installs the build tree into a scratch prefix, then builds and runs one consumer project per
# layer against it, once through find_package(OmniProf COMPONENTS ...) and once through the
# pkg-config files, and checks that each layer's link line holds only what that layer needs:
#   core  nothing but libomniprof_core (Eigen is header-only)
#   io    no Ceres, Aravis or libusb
#   full  every installed component (the umbrella header, omniprof.pc)
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()

function(check rc what)
  if(rc)
    message(FATAL_ERROR "${what} failed: ${rc}")
  endif()
endfunction()

# The link line must not name any of `forbidden` (regexes).
function(check_link_line layer line forbidden)
  foreach(pattern IN LISTS forbidden)
    if(line MATCHES "${pattern}")
      message(FATAL_ERROR "${layer} consumer links '${CMAKE_MATCH_0}': ${line}")
    endif()
  endforeach()
endfunction()

file(GLOB pc_file ${WORK}/prefix/lib/pkgconfig/omniprof.pc ${WORK}/prefix/lib/*/pkgconfig/omniprof.pc)
if(NOT pc_file)
  message(FATAL_ERROR "pkg-config file not installed")
endif()
get_filename_component(pc_dir ${pc_file} DIRECTORY)
get_filename_component(lib_dir ${pc_dir} DIRECTORY)

set(core_forbidden "opencv" "ceres" "glog" "aravis" "usb" "yaml" "fmt" "omniprof_io" "omniprof_sim")
set(io_forbidden "ceres" "glog" "aravis" "usb-1" "omniprof_sim" "omniprof_acquisition")
set(full_forbidden "")
set(core_pc omniprof-core)
set(io_pc omniprof-io)
set(full_pc omniprof)

foreach(layer core io full)
  set(out ${WORK}/${layer})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/${layer} -B ${out}/build
                          -DCMAKE_PREFIX_PATH=${WORK}/prefix RESULT_VARIABLE rc)
  check("${rc}" "${layer}: configure against the installed tree")
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${out}/build RESULT_VARIABLE rc)
  check("${rc}" "${layer}: build against the installed tree")
  file(READ ${out}/build/CMakeFiles/consumer.dir/link.txt link_line)
  check_link_line(${layer} "${link_line}" "${${layer}_forbidden}")
  execute_process(COMMAND ${out}/build/consumer ${out} RESULT_VARIABLE rc)
  check("${rc}" "${layer}: consumer")

  execute_process(COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pc_dir}
                          ${PKG_CONFIG} --cflags --libs ${${layer}_pc}
                  OUTPUT_VARIABLE pc_flags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  check("${rc}" "${layer}: pkg-config ${${layer}_pc}")
  check_link_line(${layer} "${pc_flags}" "${${layer}_forbidden}")
  separate_arguments(pc_flags UNIX_COMMAND "${pc_flags}")
  if(layer STREQUAL "full")
    file(GLOB installed_libs RELATIVE ${lib_dir} ${lib_dir}/libomniprof_*.a)
    foreach(lib IN LISTS installed_libs)
      string(REGEX REPLACE "^lib(.*)\\.a$" "-l\\1" flag ${lib})
      if(NOT flag IN_LIST pc_flags)
        message(FATAL_ERROR "omniprof.pc does not link ${lib}: ${pc_flags}")
      endif()
    endforeach()
  endif()
  execute_process(COMMAND ${CXX} ${SOURCE_DIR}/${layer}/main.cpp -o ${out}/consumer_pc ${pc_flags}
                  RESULT_VARIABLE rc)
  check("${rc}" "${layer}: build with the pkg-config flags")
  execute_process(COMMAND ${out}/consumer_pc ${out} RESULT_VARIABLE rc)
  check("${rc}" "${layer}: consumer built with the pkg-config flags")
endforeach()
