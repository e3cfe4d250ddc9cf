# Capture: sessions, the frame queue, recording, the Instrument.
omniprof_add_library(NAME omniprof_acquisition EXPORT_NAME acquisition SOURCES
  src/acquisition_options.cpp
  src/capture_session.cpp
  src/exposure_loop.cpp
  src/exposure_options.cpp
  src/profile_cycle.cpp
  src/frame_queue.cpp
  src/instrument.cpp
  src/instrument_files.cpp
  src/instrument_health.cpp
  COMPONENTS core io
  PACKAGES "fmt" "nlohmann_json 3" "Threads"
  PKGCONFIG fmt
)
target_link_libraries(omniprof_acquisition
  PUBLIC omniprof::core omniprof::io
  PRIVATE $<BUILD_INTERFACE:omniprof_io_internal> nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
