trav_add_test(trav_plugin_tests
  SOURCES CostFunctionTest.cpp ObjectiveTest.cpp ValidityCheckerTest.cpp CostLayerTest.cpp SetupTest.cpp
  LIBS trav::plugin)
