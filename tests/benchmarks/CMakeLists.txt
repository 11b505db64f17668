# Google Benchmark programs (docs/PERFORMANCE.md). They measure; they assert nothing about time.
# The figures and the commands that produce them are in docs/PERFORMANCE.md.
find_package(benchmark REQUIRED)

# A real dig recorded once per process, so the benchmarks time the states a stroke visits.
add_library(excavator_bench_recorded_dig STATIC recorded_dig.cpp)
target_link_libraries(excavator_bench_recorded_dig PUBLIC excavator_plant PRIVATE excavator_config_file)
excavator_target_defaults(excavator_bench_recorded_dig)

# excavator_add_benchmark(NAME SOURCES src... LIBS lib...)
# Builds NAME into <build>/bin and registers a smoke run with ctest (label "benchmark"): every
# benchmark of the program runs for a few iterations, so CI proves they run. No timing is checked.
function(excavator_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  excavator_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  # Google Benchmark 1.7 (Debian 12) takes the minimum time in plain seconds.
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.01)
  # A benchmark that calls SkipWithError still exits 0; its console line gives it away.
  set_tests_properties(${name}_smoke PROPERTIES LABELS benchmark TIMEOUT 120
    FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endfunction()

excavator_add_benchmark(bench_control_step SOURCES bench_control_step.cpp LIBS excavator_bench_recorded_dig)
excavator_add_benchmark(bench_plant_step SOURCES bench_plant_step.cpp LIBS excavator_bench_recorded_dig)
excavator_add_benchmark(bench_whole_scenario SOURCES bench_whole_scenario.cpp
  LIBS excavator_simulation excavator_config_file)
