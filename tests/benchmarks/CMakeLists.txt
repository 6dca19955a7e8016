# Google Benchmark programs: run them by hand (they are not tests); docs/BENCHMARKS.md records results.
if(NOT TRAV_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
add_executable(trav_planning_benchmarks PlanningBenchmarks.cpp)
target_link_libraries(trav_planning_benchmarks PRIVATE trav_plugin trav_planners trav_io benchmark::benchmark trav_warnings)
target_compile_definitions(trav_planning_benchmarks PRIVATE TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# trav::learning: inference time on one 300 x 300 BEV, training throughput, peak RSS (a timed program).
if(TARGET trav_learning)
  add_executable(trav_learning_benchmark LearningBenchmark.cpp)
  target_link_libraries(trav_learning_benchmark PRIVATE trav_learning trav_warnings opencv_core opencv_imgcodecs)
  target_include_directories(trav_learning_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # The communication of a data-parallel training step between 2 local ranks (Gloo over loopback).
  add_executable(trav_collectives_benchmark CollectivesBenchmark.cpp)
  target_link_libraries(trav_collectives_benchmark PRIVATE trav_learning trav_warnings)
  target_include_directories(trav_collectives_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/src/learning)  # DataParallel.h
endif()

# trav::online: prototype similarity over a whole BEV and the per-frame CRP update (Google Benchmark).
if(TARGET trav_online)
  add_executable(trav_online_benchmarks OnlineBenchmarks.cpp)
  target_link_libraries(trav_online_benchmarks PRIVATE trav_online benchmark::benchmark trav_warnings)
endif()
