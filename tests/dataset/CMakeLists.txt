# trav::dataset tests: a short simulated drive through BEV + labels into dataset files, the labels' precision
# against the simulator's ground truth, the index, and the errors.
if(NOT TARGET trav_dataset)
  return()
endif()
trav_add_test(trav_dataset_tests
  SOURCES BevDatasetTest.cpp
  LIBS trav::dataset trav::sim opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
