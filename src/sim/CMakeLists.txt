# trav::sim — a synthetic off-road world (heightfield terrain, materials, vegetation, analytic objects, a
# route) and its sensors (spinning LiDAR, pinhole camera), writing recorded drives in trav-drive/1 with
# ground truth. The project's test bed and demo data.
add_library(trav_sim
  Scenario.cpp
  SurfaceClass.cpp
  Recipes.cpp
  RouteBuilder.cpp
  Terrain.cpp
  Materials.cpp
  Objects.cpp
  Placement.cpp
  Raycast.cpp
  World.cpp
  TimeOfDay.cpp
  RigidCheck.cpp
  Lidar.cpp
  Camera.cpp
  Vehicle.cpp
  GroundTruth.cpp
  Simulation.cpp
)
add_library(trav::sim ALIAS trav_sim)
set_target_properties(trav_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME trav_sim)
target_include_directories(trav_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_sim
  PUBLIC trav_drive trav_core Eigen3::Eigen opencv_core
  PRIVATE trav_io opencv_imgproc opencv_imgcodecs $<BUILD_INTERFACE:trav_warnings>)

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_sim PARENT_SCOPE)
