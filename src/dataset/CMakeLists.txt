# trav::dataset — a drive as a training dataset: the BEV (trav::bev) and the self-supervised labels
# (trav::labels) of every frame as files, with the labels' precision against the drive's ground truth.
add_library(trav_dataset BevDataset.cpp)
add_library(trav::dataset ALIAS trav_dataset)
set_target_properties(trav_dataset PROPERTIES EXPORT_NAME dataset OUTPUT_NAME trav_dataset)
target_include_directories(trav_dataset PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_dataset
  PUBLIC trav_bev trav_labels trav_drive
  PRIVATE trav_io nlohmann_json::nlohmann_json $<BUILD_INTERFACE:trav_warnings>)

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_dataset PARENT_SCOPE)
