# trav::labels tests. Real data (RELLIS-3D, TRADR) is read from TRAV_SHARED_DATA_DIR and skipped when absent;
# the simulator's drives are scored only when trav::sim is built (TRAV_BUILD_PERCEPTION).
set(TRAV_LABELS_TEST_SOURCES
  LabelGridTest.cpp
  WheelTrackLabellerTest.cpp
  GroundSurfaceTest.cpp
  ObstacleDetectorTest.cpp
  TrackedDirectionsTest.cpp
  LabelGeneratorTest.cpp
  LabelPrecisionTest.cpp
  RealDataLabelsTest.cpp)
set(TRAV_LABELS_TEST_LIBS trav::labels opencv_core opencv_imgproc opencv_imgcodecs)
if(TARGET trav_sim)
  list(APPEND TRAV_LABELS_TEST_SOURCES SimulatedDrivesLabelsTest.cpp)
  list(APPEND TRAV_LABELS_TEST_LIBS trav::sim)
endif()
trav_add_test(trav_labels_tests SOURCES ${TRAV_LABELS_TEST_SOURCES} LIBS ${TRAV_LABELS_TEST_LIBS})
# TrackedDirectionsTest exercises a private helper of the library (and OctoMap, which it hides).
find_package(octomap REQUIRED)
target_include_directories(trav_labels_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/labels)
target_include_directories(trav_labels_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(trav_labels_tests PRIVATE ${OCTOMAP_LIBRARIES})
