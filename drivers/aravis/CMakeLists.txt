omniprof_add_library(NAME omniprof_aravis EXPORT_NAME aravis SOURCES
  src/aravis_config.cpp
  src/aravis_source.cpp
  src/camera_line_laser.cpp
  src/frame_indexer.cpp
  src/genicam.cpp
  src/pixel_unpack.cpp
  COMPONENTS core io laser
  PACKAGES "fmt" "nlohmann_json 3" "Threads" "pkg:ARAVIS=aravis-0.8"
  PKGCONFIG fmt aravis-0.8
)
target_link_libraries(omniprof_aravis
  PUBLIC omniprof::core omniprof::io omniprof::laser
  PRIVATE $<BUILD_INTERFACE:omniprof_io_internal> PkgConfig::ARAVIS nlohmann_json::nlohmann_json fmt::fmt
          Threads::Threads)
