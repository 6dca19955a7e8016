# trav::online tests: the CRP prototype rules, fixed mode, similarity, bank files; BEV -> odom maps.
if(NOT TARGET trav_online)
  return()
endif()
trav_add_test(trav_online_tests
  SOURCES PrototypeBankTest.cpp OdomMapProjectionTest.cpp AllocatorTuningTest.cpp SimilarityMappingTest.cpp
  LIBS trav::online trav::plugin trav::sim)
target_include_directories(trav_online_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/online)  # SimilarityKernel.h
trav_precompile_libtorch(trav_online_tests PrototypeBankTest.cpp SimilarityMappingTest.cpp)
# The live cost layer on a short simulated drive: one process, so the drive and the tiny model are made once
# (a process per test made them six times: 194 s under ASan).
trav_add_test(trav_cost_layer_tests WHOLE SECONDS 40
  SOURCES CostLayerTest.cpp
  LIBS trav::online trav::plugin trav::sim)

# Training and adaptation on generated drives: one process for the whole suite, which trains once
# (~3.7 min in Release; TRAV_SLOW_TESTS).
if(TRAV_SLOW_TESTS)
  trav_add_test(trav_generated_drive_learning_tests WHOLE SECONDS 220
    SOURCES GeneratedDriveLearningTest.cpp
    LIBS trav::online trav::dataset trav::eval trav::sim)
endif()
