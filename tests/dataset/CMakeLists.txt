# trav::dataset tests: a short simulated drive through BEV + labels into dataset files, the labels' precision
# against the simulator's ground truth, the index, and the errors.
if(NOT TARGET trav_dataset)
  return()
endif()
# One process: the suite's simulated drive is made once (a process per test made it four times).
trav_add_test(trav_dataset_tests WHOLE SECONDS 20
  SOURCES BevDatasetTest.cpp
  LIBS trav::dataset trav::sim opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
