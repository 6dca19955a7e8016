trav_add_test(trav_planners_tests
  SOURCES HybridAStarTest.cpp PlannerRegistryTest.cpp ObstacleHeuristicTest.cpp CurveLengthTableTest.cpp
    LatticeIndexTest.cpp MonotoneQueueTest.cpp
  LIBS trav::planners)
# ObstacleHeuristicTest, CurveLengthTableTest, LatticeIndexTest and MonotoneQueueTest exercise private helpers of the library.
target_include_directories(trav_planners_tests PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
