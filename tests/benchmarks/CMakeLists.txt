# Google Benchmark programs: run them by hand (they are not tests); docs/BENCHMARKS.md records results.
if(NOT TRAV_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
add_executable(trav_planning_benchmarks PlanningBenchmarks.cpp)
target_link_libraries(trav_planning_benchmarks PRIVATE trav_plugin trav_planners trav_io benchmark::benchmark trav_warnings)
target_compile_definitions(trav_planning_benchmarks PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
