find_package(OpenCV REQUIRED COMPONENTS core imgcodecs calib3d)  # cv::projectPoints cross-checks the projection
trav_add_test(trav_drive_tests
  SOURCES
    VehicleGeometryTest.cpp
    CameraModelTest.cpp
    PoseTrackTest.cpp
    RigidTransformTest.cpp
    DriveReadTest.cpp
    DriveErrorsTest.cpp
    DriveWriterTest.cpp
    RealDrivesTest.cpp
  LIBS trav::drive opencv_core opencv_imgcodecs opencv_calib3d)
