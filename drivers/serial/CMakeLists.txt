omniprof_add_library(NAME omniprof_serial EXPORT_NAME serial SOURCES src/serial_line.cpp)
# Asio is header-only here; Boost::headers carries its include path.
target_link_libraries(omniprof_serial PUBLIC omniprof::sdk PRIVATE Boost::headers Threads::Threads)
