trav_add_test(trav_curves_tests SOURCES PlanarCurveTest.cpp LIBS trav::curves)
