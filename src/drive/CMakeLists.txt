# trav::drive — recorded drives in the trav-drive/1 format (docs/DRIVE_FORMAT.md): reading and
# validating drive.yaml / frames.csv / poses.csv, sweeps (KITTI .bin, PCD: our own reader, PCL writes), images, ground truth,
# point labels; pose interpolation; camera projection; writing drives. PCL stays private (only
# PcdWriter.cpp sees it); OpenCV is public (cv::Mat is the image type of the API).
find_package(PCL 1.10 REQUIRED COMPONENTS common io)

add_library(trav_drive
  VehicleGeometry.cpp
  CameraModel.cpp
  RigidTransform.cpp
  PoseTrack.cpp
  PointCloud.cpp
  DriveSpec.cpp
  Text.cpp
  YamlReader.cpp
  DriveYaml.cpp
  DriveCsv.cpp
  DriveFiles.cpp
  SweepFiles.cpp
  KittiBinFiles.cpp
  PcdFiles.cpp
  PcdWriter.cpp
  Drive.cpp
  DriveWriter.cpp
)
add_library(trav::drive ALIAS trav_drive)
set_target_properties(trav_drive PROPERTIES EXPORT_NAME drive OUTPUT_NAME trav_drive)
target_include_directories(trav_drive PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(trav_drive SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(trav_drive
  PUBLIC trav_core Eigen3::Eigen opencv_core
  PRIVATE trav_io ${PCL_LIBRARIES} opencv_imgcodecs opencv_imgproc ${TRAV_YAML_TARGET}
    $<BUILD_INTERFACE:trav_warnings>)

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_drive PARENT_SCOPE)
