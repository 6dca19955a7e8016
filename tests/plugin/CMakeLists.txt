trav_add_test(trav_plugin_tests
  SOURCES CostFunctionTest.cpp ObjectiveTest.cpp ValidityCheckerTest.cpp CostLayerTest.cpp SetupTest.cpp
  LIBS trav::plugin)
# Hybrid-A*'s precomputed primitives against the plugin's objective and motion validator (a private helper
# of trav::planners, hence its source folder).
trav_add_test(trav_plugin_planner_tests SOURCES PrimitiveFastPathTest.cpp FootprintHeuristicTest.cpp LIBS trav::plugin trav::planners)
target_include_directories(trav_plugin_planner_tests PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
