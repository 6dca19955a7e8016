trav_add_test(trav_curves_tests SOURCES PlanarCurveTest.cpp SegmentIntegralTest.cpp LIBS trav::curves)
