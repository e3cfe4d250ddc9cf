cmake_minimum_required(VERSION 3.25)
project(omniprof_consumer LANGUAGES CXX)
find_package(OmniProf 0.1 REQUIRED)
add_executable(consumer main.cpp)
# Every exported component, so that a missing or broken export fails here.
target_link_libraries(consumer PRIVATE omniprof::core omniprof::io omniprof::sim omniprof::plot
                                       omniprof::acquisition omniprof::calibration omniprof::serial
                                       omniprof::laser omniprof::odometry omniprof::aravis omniprof::live)
