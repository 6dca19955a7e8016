# trav::bev tests: geometry, colouring with occlusion, fusion, rasterisation, files, the pipeline, and the two
# real drives of shared/data (skipped, saying so, when absent). PCL's VoxelGrid is the reference of the
# fusion's voxel filter.
find_package(PCL 1.10 REQUIRED COMPONENTS common filters)
trav_add_test(trav_bev_tests
  SOURCES
    BevGeometryTest.cpp
    ColouriserTest.cpp
    SweepFuserTest.cpp
    BevRasteriserTest.cpp
    BevFilesTest.cpp
    BevPipelineTest.cpp
    BevRealDrivesTest.cpp
  LIBS trav::bev ${PCL_LIBRARIES} opencv_core opencv_imgcodecs)
target_include_directories(trav_bev_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

if(TRAV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(trav_bev_benchmark BevBenchmark.cpp)
  target_link_libraries(trav_bev_benchmark PRIVATE trav::bev benchmark::benchmark trav_warnings)
  target_compile_definitions(trav_bev_benchmark PRIVATE TRAV_SHARED_DATA_DIR="${TRAV_SHARED_DATA_DIR}")
endif()
