add_library(omniprof_serial STATIC src/serial_line.cpp)
add_library(omniprof::serial ALIAS omniprof_serial)
omniprof_target_settings(omniprof_serial)
set_target_properties(omniprof_serial PROPERTIES EXPORT_NAME serial)
target_include_directories(omniprof_serial PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Asio is header-only here; Boost::headers carries its include path.
target_link_libraries(omniprof_serial PUBLIC omniprof::sdk PRIVATE Boost::headers Threads::Threads)

install(TARGETS omniprof_serial EXPORT OmniProfTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/omniprof DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
