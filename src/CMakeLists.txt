# trav::core — grid geometry, traversability maps and grid algorithms. Depends on Eigen only.
add_library(trav_core
  core/GridGeometry.cpp
  core/TraversabilityMap.cpp
  core/GridAlgorithms.cpp
)
add_library(trav::core ALIAS trav_core)
set_target_properties(trav_core PROPERTIES EXPORT_NAME core OUTPUT_NAME trav_core)
target_include_directories(trav_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:trav_warnings>)

# trav::io — map files: nav2 map_server YAML + PGM/PNG, trav's recorded maps, MovingAI .map, nav2 cost export.
add_library(trav_io
  io/MapServerIO.cpp
  io/RecordedMapIO.cpp
  io/MovingAiIO.cpp
  io/CostmapExport.cpp
  io/AtomicFile.cpp
  io/StagedFolder.cpp
  io/ImageFiles.cpp
  io/YamlFields.cpp
)
add_library(trav::io ALIAS trav_io)
set_target_properties(trav_io PROPERTIES EXPORT_NAME io OUTPUT_NAME trav_io)
target_link_libraries(trav_io PUBLIC trav_core opencv_core PRIVATE opencv_imgcodecs ${TRAV_YAML_TARGET}
  $<BUILD_INTERFACE:trav_warnings>)

# trav::curves — the real planar curve between two states of an OMPL SE(2)/Dubins/Reeds-Shepp space.
# Depends on OMPL only (and core's error type), so planners can use it without the map layer.
add_library(trav_curves curves/PlanarCurve.cpp curves/RobustDubinsStateSpace.cpp)
add_library(trav::curves ALIAS trav_curves)
set_target_properties(trav_curves PROPERTIES EXPORT_NAME curves OUTPUT_NAME trav_curves)
target_include_directories(trav_curves PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_curves PUBLIC trav_ompl PRIVATE $<BUILD_INTERFACE:trav_warnings>)

# trav::drive — recorded drives (trav-drive/1): reading, writing, camera model, pose interpolation.
add_subdirectory(drive)

# trav::eval — scoring predictions against ground truth (AUROC, AP, F1 at tau*, curves); no OMPL / PCL / LibTorch.
add_subdirectory(eval)

# Perception (on by default; -DTRAV_BUILD_PERCEPTION=OFF leaves out PCL and OctoMap):
# trav::sim — synthetic off-road worlds and sensors that write trav-drive/1 drives;
# trav::bev — the environmental BEV: colouring sweeps from the cameras, fusing them with odometry, rasterising;
# trav::labels — self-supervised labels: wheel tracks (eq. 4) and a conservative LiDAR + OctoMap obstacle detector;
# trav::dataset — a drive's BEVs and labels as the files the learning module trains on.
if(TRAV_BUILD_PERCEPTION)
  add_subdirectory(sim)
  add_subdirectory(bev)
  add_subdirectory(labels)
  add_subdirectory(dataset)
endif()

# trav::learning — section III-C: the encoder-decoder, the losses (eq. 5-11), training, saved models.
# LibTorch only (+ OpenCV, yaml-cpp); also builds on its own: cmake -S src/learning -B ...
# trav::online — section III-D: the prototype queue while driving and the live cost layer (needs perception).
if(TRAV_BUILD_LEARNING)
  if(Torch_FOUND)
    add_subdirectory(learning)
    if(TRAV_BUILD_PERCEPTION)
      add_subdirectory(online)
    endif()
  else()
    message(STATUS "trav::learning skipped: LibTorch (find_package(Torch)) not found; set Torch_DIR to build it")
  endif()
endif()

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_core trav_io trav_curves PARENT_SCOPE)
