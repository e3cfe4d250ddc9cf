omniprof_add_library(NAME omniprof_serial EXPORT_NAME serial SOURCES src/serial_line.cpp
  COMPONENTS core
  PACKAGES "Threads")
# Asio is header-only here; Boost::headers carries its include path.
target_link_libraries(omniprof_serial PUBLIC omniprof::core PRIVATE $<BUILD_INTERFACE:Boost::headers> Threads::Threads)
