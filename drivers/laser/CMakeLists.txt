omniprof_add_library(NAME omniprof_laser EXPORT_NAME laser SOURCES
  src/cube_laser.cpp
  src/laser_group.cpp
  src/laser_group_switch.cpp
  src/laser_session.cpp
  src/obis_laser.cpp
  src/open_laser.cpp
  src/reply_number.cpp
  src/shutdown_signals.cpp
  src/usb_enable_laser.cpp
  src/usb_io_board.cpp
  src/usb_io_protocol.cpp
  COMPONENTS core acquisition serial
  PACKAGES "fmt" "Threads" "pkg:LIBUSB=libusb-1.0"
  PKGCONFIG fmt libusb-1.0
)
target_link_libraries(omniprof_laser
  PUBLIC omniprof::core omniprof::acquisition omniprof::serial
  PRIVATE PkgConfig::LIBUSB fmt::fmt Threads::Threads)
