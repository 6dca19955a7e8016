trav_add_test(trav_core_tests
  SOURCES GridGeometryTest.cpp TraversabilityMapTest.cpp GridAlgorithmsTest.cpp
  LIBS trav::core)
