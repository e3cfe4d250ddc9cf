find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET GLOBAL aravis-0.8)

omniprof_add_library(NAME omniprof_aravis EXPORT_NAME aravis SOURCES
  src/aravis_config.cpp
  src/aravis_source.cpp
  src/camera_line_laser.cpp
  src/frame_indexer.cpp
  src/genicam.cpp
  src/pixel_unpack.cpp
)
target_link_libraries(omniprof_aravis
  PUBLIC omniprof::sdk omniprof::laser
  PRIVATE PkgConfig::ARAVIS fmt::fmt Threads::Threads)
