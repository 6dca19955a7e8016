// Every bad input is an InputError whose message names the file and the field or line.
#include "trav/drive/Drive.h"
#include "trav/drive/RigidTransform.h"

#include "DriveTestSupport.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace trav::drive
{
    namespace
    {
        using test::expectInputError;
        using test::replaced;
        using test::smallDriveYaml;
        using test::smallFramesCsv;
        using test::smallPosesCsv;
        using test::TempDir;

        /// Opens the small drive with drive.yaml changed by one replacement and expects an error naming
        /// drive.yaml and `parts`.
        void expectYamlError(const std::string &from, const std::string &to, std::initializer_list<std::string> parts)
        {
            TempDir dir;
            test::writeSmallDrive(dir, replaced(smallDriveYaml(), from, to));
            expectInputError([&] { Drive::open(dir.str()); }, {dir.file("drive.yaml") + ": "});
            expectInputError([&] { Drive::open(dir.str()); }, parts);
        }

        void expectFramesError(const std::string &frames, std::initializer_list<std::string> parts)
        {
            TempDir dir;
            test::writeSmallDrive(dir, smallDriveYaml(), frames);
            expectInputError([&] { Drive::open(dir.str()); }, {dir.file("frames.csv") + ": "});
            expectInputError([&] { Drive::open(dir.str()); }, parts);
        }

        void expectPosesError(const std::string &poses, std::initializer_list<std::string> parts)
        {
            TempDir dir;
            test::writeSmallDrive(dir, smallDriveYaml(), smallFramesCsv(), poses);
            expectInputError([&] { Drive::open(dir.str()); }, {dir.file("poses.csv") + ": "});
            expectInputError([&] { Drive::open(dir.str()); }, parts);
        }

        const std::string kPosesHeader = "stamp,T00,T01,T02,T03,T10,T11,T12,T13,T20,T21,T22,T23\n";
    }  // namespace

    TEST(DriveErrors, MissingFolderAndMissingDriveYaml)
    {
        TempDir dir;
        expectInputError([&] { Drive::open(dir.file("nowhere")); }, {"nowhere", "missing"});
        expectInputError([&] { Drive::open(dir.str()); }, {"drive.yaml", "missing file"});
    }

    TEST(DriveErrors, YamlSyntaxError)
    {
        expectYamlError("name: small\n", "name: [small\n", {"YAML syntax error", "line"});
    }

    TEST(DriveErrors, FormatMustBeExact)
    {
        expectYamlError("format: trav-drive/1", "format: trav-drive/2", {"format", "trav-drive/1", "trav-drive/2"});
        expectYamlError("format: trav-drive/1\n", "", {"field 'format': missing"});
    }

    TEST(DriveErrors, MissingFieldsAreNamed)
    {
        expectYamlError("  track_width: 1.5\n", "", {"field 'vehicle.track_width': missing"});
        expectYamlError("name: small\n", "", {"field 'name': missing"});
        expectYamlError("vehicle:\n", "vehicle_:\n", {"vehicle_", "unknown field"});
        expectYamlError("    height: 6\n", "", {"field 'cameras[0].height': missing"});
        expectYamlError("  T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 1.8,  0, 0, 0, 1]\n", "",
                        {"field 'lidar.T_vehicle_lidar': missing"});
        expectYamlError("poses: poses.csv\n", "", {"field 'poses': missing"});
        expectYamlError("  traversable: [1, 3]\n", "", {"field 'point_labels.traversable': missing"});
    }

    TEST(DriveErrors, WrongTypesAreNamed)
    {
        expectYamlError("wheelbase: 2.5", "wheelbase: long", {"vehicle.wheelbase", "wrong type", "long"});
        expectYamlError("width: 8", "width: 8.5", {"cameras[0].width", "integer"});
        expectYamlError("K: [10, 0, 3.5, 0, 10, 2.5, 0, 0, 1]", "K: [10, 0, 3.5, 0, 10, 2.5, 0, 0]",
                        {"cameras[0].K", "9 numbers", "8"});
        expectYamlError("K: [10, 0, 3.5, 0, 10, 2.5, 0, 0, 1]", "K: [10, 0, 3.5, 0, 10, 2.5, 0, 1, 1]",
                        {"cameras[0].K", "fx, s, cx, 0, fy, cy, 0, 0, 1"});
        expectYamlError("distortion_model: plumb_bob", "distortion_model: fisheye", {"cameras[0].distortion_model", "fisheye"});
        expectYamlError("distortion: [-0.1, 0.01, 0.001, -0.001, 0.0]", "distortion: [-0.1, 0.01]",
                        {"cameras[0].distortion", "5 numbers"});
        expectYamlError("  traversable: [1, 3]", "  traversable: [1, grass]", {"point_labels.traversable", "element 1"});
        expectYamlError("  non_traversable: [4]", "  non_traversable: [4, 3]", {"point_labels", "3", "both"});
        expectYamlError("name: left", "name: front", {"cameras[1].name", "front"});
        expectYamlError("  wheelbase: 2.5", "  wheelbase: -2.5", {"vehicle.wheelbase", "> 0"});
        expectYamlError("  folder: lidar", "  folder: /abs/lidar", {"lidar.folder", "relative"});
        expectYamlError("frames: frames.csv", "frames: ../frames.csv", {"frames", ".."});
    }

    TEST(DriveErrors, TransformsNeedARigidRotationAndAHomogeneousLastRow)
    {
        expectYamlError("T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 1.8,  0, 0, 0, 1]",
                        "T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 1.8,  0, 0, 1, 1]",
                        {"lidar.T_vehicle_lidar", "last row"});
        expectYamlError("T_camera_lidar: [0, -1, 0, 0,  0, 0, -1, 0.1,  1, 0, 0, -0.2,  0, 0, 0, 1]",
                        "T_camera_lidar: [0, -1, 0, 0,  0, 0, -1, 0.1,  1, 0.1, 0, -0.2,  0, 0, 0, 1]",
                        {"cameras[0].T_camera_lidar", "not orthonormal"});
        expectYamlError("T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 1.8,  0, 0, 0, 1]",
                        "T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, -1, 1.8,  0, 0, 0, 1]",
                        {"lidar.T_vehicle_lidar", "det(R)"});
        expectYamlError("T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 1.8,  0, 0, 0, 1]",
                        "T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 1.8,  0, 0, 0]",
                        {"lidar.T_vehicle_lidar", "16 numbers"});
    }

    TEST(DriveErrors, SlightlyOffRotationsAreReorthonormalised)
    {
        TempDir dir;
        test::writeSmallDrive(
            dir, replaced(smallDriveYaml(), "T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 1.8,  0, 0, 0, 1]",
                          "T_vehicle_lidar: [1.001, 0, 0, 0.5,  0, 0.999, 0.002, 0,  0, 0, 1, 1.8,  0, 0, 0, 1]"),
            smallFramesCsv(), replaced(smallPosesCsv(), "100.4,1,0,0,1,0,1,0,0,0,0,1,0", "100.4,1.003,0,0,1,0,1,0,0,0,0,0.998,0"));
        const Drive drive = Drive::open(dir.str());
        EXPECT_LT(orthonormalityError(drive.spec().lidar.T_vehicle_lidar.linear()), 1e-14);
        EXPECT_TRUE(drive.poses().poses()[1].linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    }

    TEST(DriveErrors, MissingFoldersAndFilesNamedByTheYaml)
    {
        for (const std::string folder : {"lidar", "camera_left", "gt", "gt_points"})
        {
            TempDir dir;
            test::writeSmallDrive(dir);
            test::fs::remove(dir.file(folder));
            expectInputError([&] { Drive::open(dir.str()); }, {"drive.yaml", ".folder", dir.file(folder), "missing"});
        }
        TempDir dir;
        test::writeSmallDrive(dir, smallDriveYaml() + "world_gt: world.yaml\n");
        expectInputError([&] { Drive::open(dir.str()); }, {"world_gt", dir.file("world.yaml"), "missing"});
        test::fs::remove(dir.file("frames.csv"));
        test::writeText(dir.file("world.yaml"), "image: w.png\n");
        expectInputError([&] { Drive::open(dir.str()); }, {dir.file("frames.csv"), "missing file"});
        test::writeText(dir.file("frames.csv"), smallFramesCsv());
        test::fs::remove(dir.file("poses.csv"));
        expectInputError([&] { Drive::open(dir.str()); }, {dir.file("poses.csv"), "missing file"});
    }

    TEST(DriveErrors, FramesHeaderMustMatchTheCameras)
    {
        expectFramesError("stamp,lidar,camera_front\n1,lidar/a.bin,\n", {"line 1", "header", "camera_left"});
        expectFramesError("stamp,lidar,camera_front,camera_left,camera_rear\n",
                          {"line 1", "camera_rear", "not a camera of drive.yaml"});
        expectFramesError("stamp,lidar,camera_front,camera_front\n", {"line 1", "twice"});
        expectFramesError("time,lidar,camera_front,camera_left\n", {"line 1", "stamp,lidar"});
        expectFramesError("", {"empty file"});
        // Any order of the camera columns is fine.
        TempDir dir;
        test::writeSmallDrive(dir, smallDriveYaml(), "stamp,lidar,camera_left,camera_front\n1,lidar/a.bin,l.png,f.png\n");
        const Drive drive = Drive::open(dir.str());
        EXPECT_EQ(drive.frames()[0].camera_files.at("front"), "f.png");
        EXPECT_EQ(drive.frames()[0].camera_files.at("left"), "l.png");
    }

    TEST(DriveErrors, FrameStampsMustIncreaseStrictly)
    {
        const std::string header = "stamp,lidar,camera_front,camera_left\n";
        expectFramesError(header + "5.0,lidar/a.bin,,\n4.999,lidar/b.bin,,\n", {"line 3", "not sorted", "4.999"});
        expectFramesError(header + "5.0,lidar/a.bin,,\n\n5.000,lidar/b.bin,,\n", {"line 4", "duplicate stamp", "5.000"});
        // 1725981157.851716757 and ...758 are one double apart at most; compared as text they differ.
        TempDir dir;
        test::writeSmallDrive(dir, smallDriveYaml(),
                              header + "1725981157.851716757,lidar/a.bin,,\n1725981157.851716758,lidar/b.bin,,\n");
        EXPECT_EQ(Drive::open(dir.str()).frames().size(), 2u);
    }

    TEST(DriveErrors, FrameRowsAreChecked)
    {
        const std::string header = "stamp,lidar,camera_front,camera_left\n";
        expectFramesError(header + "1,lidar/a.bin,\n", {"line 2", "expected 4 cells, got 3"});
        expectFramesError(header + "1e3,lidar/a.bin,,\n", {"line 2", "stamp '1e3'"});
        expectFramesError(header + "-1,lidar/a.bin,,\n", {"line 2", "stamp '-1'"});
        expectFramesError(header + "1,,,\n", {"line 2", "lidar: empty"});
        expectFramesError(header + "1,lidar/a.txt,,\n", {"line 2", "not a .bin or .pcd"});
        expectFramesError(header + "1,lidar/a.bin,,\n2,other/a.bin,,\n", {"line 3", "stem 'a'", "line 2"});
        expectFramesError(header + "1,/tmp/a.bin,,\n", {"line 2", "relative"});
    }

    TEST(DriveErrors, PoseStampsMustIncreaseStrictly)
    {
        expectPosesError(kPosesHeader + "2,1,0,0,0,0,1,0,0,0,0,1,0\n1,1,0,0,0,0,1,0,0,0,0,1,0\n", {"line 3", "not sorted"});
        expectPosesError(kPosesHeader + "2,1,0,0,0,0,1,0,0,0,0,1,0\n2.0,1,0,0,0,0,1,0,0,0,0,1,0\n",
                         {"line 3", "duplicate stamp"});
    }

    TEST(DriveErrors, PoseRowsAreChecked)
    {
        expectPosesError("stamp,T00\n", {"line 1", "header"});
        expectPosesError(kPosesHeader + "1,1,0,0,0,0,1,0,0,0,0,1\n", {"line 2", "13 cells"});
        expectPosesError(kPosesHeader + "1,1,0,0,0,0,1,0,x,0,0,1,0\n", {"line 2", "T13", "'x'"});
        expectPosesError(kPosesHeader + "1,1,0,0,0,0,1,0,0,0,0,1,0\n2,1,0.2,0,0,0,1,0,0,0,0,1,0\n",
                         {"line 3", "not orthonormal"});
        expectPosesError(kPosesHeader + "1,1,0,0,nan,0,1,0,0,0,0,1,0\n", {"line 2", "T03"});
    }

    TEST(DriveErrors, MissingAndTruncatedSweeps)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        const Drive drive = Drive::open(dir.str());
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {dir.file("lidar/a.bin"), "missing sweep file"});
        test::writeBytes(dir.file("lidar/a.bin"), "0123456789abcdefXYZ", 19);
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {dir.file("lidar/a.bin"), "truncated", "19 bytes"});
        expectInputError([&] { drive.sweepPointCount(drive.frames()[0]); }, {dir.file("lidar/a.bin"), "truncated"});
    }

    TEST(DriveErrors, TruncatedOrCorruptPcd)
    {
        TempDir dir;
        test::writeSmallDrive(dir, smallDriveYaml(), "stamp,lidar,camera_front,camera_left\n1,lidar/p.pcd,,\n");
        const Drive drive = Drive::open(dir.str());
        const std::string path = dir.file("lidar/p.pcd");
        const std::string header = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4\nHEIGHT 1\n"
                                   "POINTS 4\nDATA binary\n";
        const std::string data(4 * 12 - 5, '\0');  // 5 bytes short
        test::writeText(path, header + data);
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "corrupt PCD"});
        test::writeText(path, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\nDATA ascii\n1 2 3\n4 5 6\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "corrupt PCD"});
        test::writeText(path, "garbage\n");  // PCL itself crashes on a file without FIELDS
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "corrupt PCD"});
        test::writeText(path, "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "no field 'z'"});
        test::writeText(path, "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "differ in length"});
        test::writeText(path, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 3\nDATA ascii\n1 2 3\n");
        expectInputError([&] { drive.sweepPointCount(drive.frames()[0]); }, {path, "POINTS 3"});
        // Headers that promise more than the file holds or the limits allow: refused before PCL allocates.
        test::writeText(path, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 100000000\nPOINTS 100000000\nDATA binary\n1234");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "kMaxPointsPerSweep"});
        test::writeText(path, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967296\nHEIGHT 4294967296\nDATA binary\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "WIDTH 4294967296"});  // 2^64: no wrap to 0
        test::writeText(path, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000\nDATA binary\n" + std::string(100, '\0'));
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "12000 bytes of binary data", "holds 100"});
        test::writeText(path, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 x\nWIDTH 1\nDATA ascii\n1 2 3\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "COUNT 'x'"});
        // A libFuzzer finding (tests/fuzz, pcd): PCL matches keywords by prefix and segfaults on this header's
        // "WI.7" line; only PCD v0.7's keywords, each once, reach PCL.
        test::writeText(path, "# .PCD v0.7\nVERSION 01 1 1\nWI.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
                              "COUNT 1 1 1 1\nWIDTH 2\nHEIGHD 1\nVIEWPOIM-NT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                              "1 2 3 0.5\n4 5 nan 1\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "unknown header line 'WI.7'"});
        test::writeText(path, "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nWIDTH 1\nDATA ascii\n1 2 3\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "WIDTH twice"});
        // Another: form feeds before "x" split differently in PCL, which then read no field x.
        test::writeText(path, "FIELDS \f\fx y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "header line 1", "printable ASCII"});
        // And a third: a line holding a lone carriage return made PCL misread the header and segfault.
        test::writeText(path, "\r\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "header line 1", "starts with white space"});
        // And a fourth: vertical tabs, alone and before a comment.
        test::writeText(path, "\v\n\v\v# .PCD v0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "header line 1", "printable ASCII"});
        // Windows line ends stay readable.
        test::writeText(path, "FIELDS x y z\r\nSIZE 4 4 4\r\nTYPE F F F\r\nCOUNT 1 1 1\r\nWIDTH 1\r\nHEIGHT 1\r\n"
                              "POINTS 1\r\nDATA ascii\r\n1 2 3\r\n");
        EXPECT_EQ(drive.loadSweep(drive.frames()[0]).size(), 1u);
    }

    TEST(DriveErrors, ImagesOfTheWrongSizeOrMissing)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        const Drive drive = Drive::open(dir.str());
        const Frame &frame = drive.frames()[0];
        expectInputError([&] { drive.loadImage(frame, "front"); }, {dir.file("camera_front/a.png"), "does not exist"});
        ASSERT_TRUE(cv::imwrite(dir.file("camera_front/a.png"), cv::Mat(5, 8, CV_8UC3, cv::Scalar(1, 2, 3))));
        expectInputError([&] { drive.loadImage(frame, "front"); },
                         {dir.file("camera_front/a.png"), "8 x 5", "'front' is 8 x 6"});
        test::writeText(dir.file("camera_front/a.png"), "not a png");
        expectInputError([&] { drive.loadImage(frame, "front"); }, {dir.file("camera_front/a.png"), "not a PNG"});
        expectInputError([&] { drive.loadImage(drive.frames()[1], "left"); },
                         {"frames.csv", "frame 'b'", "no image from camera 'left'"});
        expectInputError([&] { drive.loadImage(frame, "rear"); }, {"no camera 'rear'"});
    }

    TEST(DriveErrors, BadGroundTruth)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        const Drive drive = Drive::open(dir.str());
        const Frame &frame = drive.frames()[0];
        const std::string path = dir.file("gt/a.png");
        expectInputError([&] { drive.loadGroundTruth(frame); }, {path, "does not exist"});
        ASSERT_TRUE(cv::imwrite(path, cv::Mat(300, 200, CV_8UC1, cv::Scalar(128))));
        expectInputError([&] { drive.loadGroundTruth(frame); }, {path, "200 x 300", "300 x 300"});
        cv::Mat values(300, 300, CV_8UC1, cv::Scalar(128));
        values.at<std::uint8_t>(10, 10) = 100;
        ASSERT_TRUE(cv::imwrite(path, values));
        expectInputError([&] { drive.loadGroundTruth(frame); }, {path, "0 (non-traversable), 128 (unknown) and 255"});
        ASSERT_TRUE(cv::imwrite(path, cv::Mat(300, 300, CV_8UC3, cv::Scalar(128, 128, 128))));
        expectInputError([&] { drive.loadGroundTruth(frame); }, {path, "single channel"});
    }

    TEST(DriveErrors, PointLabelsMustMatchTheSweep)
    {
        TempDir dir;
        test::writeSmallDrive(dir);
        test::writeKittiBin(dir.file("lidar/a.bin"), {1, 2, 3, 0, 4, 5, 6, 0});
        const Drive drive = Drive::open(dir.str());
        const std::string path = dir.file("gt_points/a.label");
        expectInputError([&] { drive.loadPointLabels(drive.frames()[0]); }, {path, "missing"});
        const std::uint32_t three[3] = {1, 2, 3};
        test::writeBytes(path, three, sizeof(three));
        expectInputError([&] { drive.loadPointLabels(drive.frames()[0]); }, {path, "3 labels", "has 2 points"});
        test::writeBytes(path, three, 7);
        expectInputError([&] { drive.loadPointLabels(drive.frames()[0]); }, {path, "truncated"});
    }

    TEST(DriveErrors, OptionalPartsThatAreAbsent)
    {
        TempDir dir;
        std::string yaml = smallDriveYaml();
        yaml = yaml.substr(0, yaml.find("gt:\n"));
        test::writeSmallDrive(dir, yaml);
        const Drive drive = Drive::open(dir.str());
        expectInputError([&] { drive.loadGroundTruth(drive.frames()[0]); }, {"drive.yaml", "no ground truth"});
        expectInputError([&] { drive.loadPointLabels(drive.frames()[0]); }, {"drive.yaml", "no point labels"});
    }
}  // namespace trav::drive
