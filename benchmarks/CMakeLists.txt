find_package(benchmark REQUIRED)

# One Google Benchmark program per area; figures go into docs/performance.md.
function(omniprof_benchmark name)
  add_executable(${name} ${ARGN})
  omniprof_program_settings(${name})
  target_link_libraries(${name} PRIVATE omniprof::sdk benchmark::benchmark_main)
endfunction()

omniprof_benchmark(bench_io bench_io.cpp)
