find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)

omniprof_add_library(NAME omniprof_laser EXPORT_NAME laser SOURCES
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
target_link_libraries(omniprof_laser
  PUBLIC omniprof::sdk omniprof::serial
  PRIVATE PkgConfig::LIBUSB fmt::fmt Threads::Threads)
