# Google Benchmark micro-benchmarks: span loops, edge set-up, fast-Phong set-up, BVH traversal.
# Built with the tests but not run as timed tests; ctest runs each once (label bench-smoke) so a
# broken benchmark is noticed. Run them for numbers: build-*/bin/shadelab_micro_bench
if(NOT SHADELAB_BENCHMARKS)
  return()
endif()
find_package(benchmark CONFIG REQUIRED)
file(GLOB SHADELAB_MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(shadelab_micro_bench ${SHADELAB_MICRO_SOURCES})
target_link_libraries(shadelab_micro_bench PRIVATE shadelab_core benchmark::benchmark shadelab_warnings)
# One iteration of every benchmark (SHADELAB_BENCH_SMOKE makes each run a single iteration).
add_test(NAME bench.smoke COMMAND shadelab_micro_bench --benchmark_min_time=0)
set_tests_properties(bench.smoke PROPERTIES LABELS bench-smoke ENVIRONMENT SHADELAB_BENCH_SMOKE=1 TIMEOUT 120)
