find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET GLOBAL aravis-0.8)

add_library(omniprof_aravis STATIC
  src/aravis_config.cpp
  src/aravis_source.cpp
  src/camera_line_laser.cpp
  src/genicam.cpp
  src/pixel_unpack.cpp
)
add_library(omniprof::aravis ALIAS omniprof_aravis)
omniprof_target_settings(omniprof_aravis)
set_target_properties(omniprof_aravis PROPERTIES EXPORT_NAME aravis)
target_include_directories(omniprof_aravis PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(omniprof_aravis
  PUBLIC omniprof::sdk omniprof::laser
  PRIVATE PkgConfig::ARAVIS fmt::fmt Threads::Threads)

install(TARGETS omniprof_aravis EXPORT OmniProfTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/omniprof DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
