# trav::learning tests: losses (hand-computed values, finite-difference gradients), K-means and queues,
# model files, the BEV folder reader, and a tiny end-to-end training on a generated BEV folder
# (SyntheticBevData.h; colour alone does not separate its classes).
trav_add_test(trav_learning_tests
  SOURCES LossesTest.cpp PrototypesTest.cpp ModelFilesTest.cpp DatasetTest.cpp TrainingTest.cpp BaselinesTest.cpp
    DistributedTrainingTest.cpp
  LIBS trav::learning opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(trav_learning_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/learning)  # ValidationScore.h
trav_precompile_libtorch(trav_learning_tests LossesTest.cpp PrototypesTest.cpp ModelFilesTest.cpp DatasetTest.cpp
  TrainingTest.cpp BaselinesTest.cpp DistributedTrainingTest.cpp)
