trav_add_test(trav_planners_tests
  SOURCES HybridAStarTest.cpp PlannerRegistryTest.cpp ObstacleHeuristicTest.cpp
  LIBS trav::planners)
# ObstacleHeuristicTest exercises a private helper of the library.
target_include_directories(trav_planners_tests PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
