find_package(benchmark REQUIRED)

# One Google Benchmark program per area; figures go into docs/performance.md.
function(omniprof_benchmark name)
  add_executable(${name} ${ARGN})
  omniprof_program_settings(${name})
  target_link_libraries(${name} PRIVATE omniprof::core omniprof::io omniprof::sim benchmark::benchmark_main)
endfunction()

omniprof_benchmark(bench_io bench_io.cpp)

# Uses the synthetic frames of tests/support for a line of known radius.
if(OMNIPROF_BUILD_TESTS)
  add_executable(bench_extract bench_extract.cpp)
  omniprof_program_settings(bench_extract)
  target_link_libraries(bench_extract PRIVATE omniprof::core omniprof::sim omniprof_extract_baselines omniprof_synthetic_frame benchmark::benchmark
                                        ${OpenCV_LIBS})
endif()
omniprof_benchmark(bench_sim bench_sim.cpp)

omniprof_benchmark(bench_odometry bench_odometry.cpp)
target_link_libraries(bench_odometry PRIVATE omniprof::odometry)

# The bare Aravis grab loop that capture_speed.sh compares `omniprof capture` with.
if(TARGET omniprof::aravis)
  add_executable(aravis_grab aravis_grab.cpp)
  omniprof_program_settings(aravis_grab)
  target_link_libraries(aravis_grab PRIVATE omniprof::core PkgConfig::ARAVIS fmt::fmt)
endif()

# The live server's cost to the producer with several clients (run in a network namespace).
omniprof_benchmark(bench_live bench_live.cpp)
target_link_libraries(bench_live PRIVATE omniprof::live Boost::headers)

# Trajectory refinement against extraction on a 400-frame drive.
omniprof_benchmark(bench_refine bench_refine.cpp)
target_link_libraries(bench_refine PRIVATE omniprof::calibration omniprof_drive_profiles)
