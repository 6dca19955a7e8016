# trav::labels tests. Real data (RELLIS-3D, TRADR) is read from TRAV_SHARED_DATA_DIR and skipped when absent;
# the simulator's drives are scored only when trav::sim is built (TRAV_BUILD_SIMULATOR).
set(TRAV_LABELS_TEST_SOURCES
  LabelGridTest.cpp
  WheelTrackLabellerTest.cpp
  GroundSurfaceTest.cpp
  ObstacleDetectorTest.cpp
  LabelGeneratorTest.cpp
  LabelPrecisionTest.cpp
  RealDataLabelsTest.cpp)
set(TRAV_LABELS_TEST_LIBS trav::labels opencv_core opencv_imgproc opencv_imgcodecs)
if(TARGET trav_sim)
  list(APPEND TRAV_LABELS_TEST_SOURCES SimulatedDrivesLabelsTest.cpp)
  list(APPEND TRAV_LABELS_TEST_LIBS trav::sim)
endif()
trav_add_test(trav_labels_tests SOURCES ${TRAV_LABELS_TEST_SOURCES} LIBS ${TRAV_LABELS_TEST_LIBS})
