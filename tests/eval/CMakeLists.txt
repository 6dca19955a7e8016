trav_add_test(trav_eval_tests
  SOURCES BinaryMetricsTest.cpp ScoreHistogramTest.cpp ReliabilityTest.cpp CalibrationTest.cpp DriveEvaluationTest.cpp EvalTestDrive.cpp
  LIBS trav::eval opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)

if(TRAV_BUILD_DEMOS)
  # `trav eval` end to end: the binary, its exit codes, and nothing written on bad input.
  trav_add_test(trav_eval_cli_tests
    SOURCES EvalCliTest.cpp EvalTestDrive.cpp
    LIBS trav::eval opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
  target_compile_definitions(trav_eval_cli_tests PRIVATE TRAV_CLI="$<TARGET_FILE:trav>")
  add_dependencies(trav_eval_cli_tests trav)
  if(TARGET trav_dataset)  # trav eval scores point-label drives (RELLIS-3D) with the perception modules only
    target_compile_definitions(trav_eval_cli_tests PRIVATE TRAV_TEST_POINT_LABEL_TRUTH)
  endif()
endif()
