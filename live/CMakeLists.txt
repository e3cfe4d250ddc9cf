# The live view: HTTP page and Foxglove WebSocket server (docs/live.md).
omniprof_add_library(NAME omniprof_live EXPORT_NAME live SOURCES
  src/camera_thumbnail.cpp
  src/foxglove_messages.cpp
  src/listen_address.cpp
  src/live_assets.cpp
  src/live_buffer_pool.cpp
  src/live_hub.cpp
  src/live_publisher.cpp
  src/live_server.cpp
  src/live_status.cpp
  src/static_files.cpp
  src/ws_client.cpp
  COMPONENTS core io
  PACKAGES "Boost 1.74" "nlohmann_json 3" "fmt" "OpenCV 4 COMPONENTS core imgproc imgcodecs" "Threads"
  PKGCONFIG fmt opencv4
)
target_link_libraries(omniprof_live
  PUBLIC omniprof::core omniprof::io
  PRIVATE Boost::headers nlohmann_json::nlohmann_json fmt::fmt ${OpenCV_LIBS} Threads::Threads)
target_compile_definitions(omniprof_live PRIVATE OMNIPROF_LIVE_SOURCE_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/web")
# The internal headers (protocol JSON, static files) include Beast.
target_link_libraries(omniprof_live_internal INTERFACE Boost::headers)

install(DIRECTORY web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/omniprof/live)
