find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)

add_library(omniprof_laser STATIC
  src/cube_laser.cpp
  src/laser_group.cpp
  src/laser_session.cpp
  src/obis_laser.cpp
  src/open_laser.cpp
  src/reply_number.cpp
  src/shutdown_signals.cpp
  src/usb_enable_laser.cpp
  src/usb_io_board.cpp
  src/usb_io_protocol.cpp
)
add_library(omniprof::laser ALIAS omniprof_laser)
omniprof_target_settings(omniprof_laser)
set_target_properties(omniprof_laser PROPERTIES EXPORT_NAME laser)
target_include_directories(omniprof_laser PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(omniprof_laser
  PUBLIC omniprof::sdk omniprof::serial
  PRIVATE PkgConfig::LIBUSB fmt::fmt Threads::Threads)

install(TARGETS omniprof_laser EXPORT OmniProfTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/omniprof DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
