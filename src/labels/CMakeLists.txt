# trav::labels — self-supervised BEV labels (method paper, section III-B): traversable under the wheel tracks
# of past and future poses (eq. 4), non-traversable where a conservative LiDAR obstacle detector (slope-aware
# ground, height band, OctoMap confirmation over frames) is sure; precision / recall against ground truth.
# OctoMap stays private (only ObstacleDetector.cpp sees it).
find_package(octomap REQUIRED)

add_library(trav_labels
  LabelGrid.cpp
  LabelValues.cpp
  StripRaster.cpp
  WheelTrackLabeller.cpp
  GroundSurface.cpp
  ObstacleDetector.cpp
  ObstacleFootprint.cpp
  TrackedDirections.cpp
  LabelGenerator.cpp
  LabelPrecision.cpp
)
add_library(trav::labels ALIAS trav_labels)
set_target_properties(trav_labels PROPERTIES EXPORT_NAME labels OUTPUT_NAME trav_labels)
target_include_directories(trav_labels PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(trav_labels SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(trav_labels
  PUBLIC trav_drive trav_core opencv_core
  PRIVATE trav_io ${OCTOMAP_LIBRARIES} opencv_imgcodecs $<BUILD_INTERFACE:trav_warnings>)

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_labels PARENT_SCOPE)
