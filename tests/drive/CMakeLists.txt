find_package(OpenCV REQUIRED COMPONENTS core imgcodecs calib3d)  # cv::projectPoints cross-checks the projection
find_package(PCL 1.10 REQUIRED COMPONENTS common io)  # PCL's writer is the oracle of trav's PCD reader
trav_add_test(trav_drive_tests
  SOURCES
    VehicleGeometryTest.cpp
    CameraModelTest.cpp
    PoseTrackTest.cpp
    RigidTransformTest.cpp
    DriveReadTest.cpp
    DriveErrorsTest.cpp
    PcdReaderTest.cpp
    DriveWriterTest.cpp
    RealDrivesTest.cpp
  LIBS trav::drive opencv_core opencv_imgcodecs opencv_calib3d ${PCL_LIBRARIES})
target_include_directories(trav_drive_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
