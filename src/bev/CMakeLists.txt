# trav::bev — the environmental BEV (method paper, section III-A): colouring LiDAR sweeps from the cameras
# (eq. 1, with a depth buffer per camera), fusing sweeps over time with odometry (eq. 2-3) in a bounded voxel
# map, rasterising the vehicle-centred BEV (colour, heights above the local ground, density, observed) and
# its files. PCL and OpenCV's modules beyond core stay private.
find_package(PCL 1.10 REQUIRED COMPONENTS common filters)

add_library(trav_bev
  BevGeometry.cpp
  BevOptions.cpp
  ColouredCloud.cpp
  CameraProjector.cpp
  DepthBuffer.cpp
  Colouriser.cpp
  TileStore.cpp
  SweepFuser.cpp
  GroundEstimate.cpp
  BevRasteriser.cpp
  BevImage.cpp
  BevPipeline.cpp
  BevFiles.cpp
)
add_library(trav::bev ALIAS trav_bev)
set_target_properties(trav_bev PROPERTIES EXPORT_NAME bev OUTPUT_NAME trav_bev)
target_include_directories(trav_bev PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(trav_bev SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(trav_bev
  PUBLIC trav_drive trav_core
  PRIVATE trav_io ${PCL_LIBRARIES} opencv_core opencv_imgproc opencv_imgcodecs
    $<BUILD_INTERFACE:trav_warnings>)

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_bev PARENT_SCOPE)
