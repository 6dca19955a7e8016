# trav::eval — scoring traversability predictions against ground truth: AUROC, AP, ROC / PR curves, F1 at
# the F1-maximising threshold; scoring a prediction folder against a drive's gt/; metrics.json, curves.csv,
# curves.png; the prediction image writer / reader. No OMPL, PCL or LibTorch: learning, the live cost layer
# and the baselines call it.
add_library(trav_eval
  BinaryMetrics.cpp
  ScoreHistogram.cpp
  PredictionImage.cpp
  EvalFiles.cpp
  DriveEvaluation.cpp
  EvaluationReport.cpp
  CurvePlot.cpp
  Reliability.cpp
  Calibration.cpp
)
add_library(trav::eval ALIAS trav_eval)
set_target_properties(trav_eval PROPERTIES EXPORT_NAME eval OUTPUT_NAME trav_eval)
target_include_directories(trav_eval PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_eval
  PUBLIC trav_core opencv_core
  PRIVATE trav_io opencv_imgcodecs opencv_imgproc ${TRAV_YAML_TARGET}
    $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:trav_warnings>)

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_eval PARENT_SCOPE)
