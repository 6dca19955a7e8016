// trav reads PCD sweeps with its own parser; PCL's writer is the oracle for what well-formed files hold (the three
// encodings, every numeric type, fields of several values, organised clouds), and malformed bodies are errors
// that name the file and the line or the data.
#include "trav/drive/Drive.h"

#include "DriveTestSupport.h"

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace trav::drive
{
    namespace
    {
        using test::expectInputError;
        using test::TempDir;

        /// Fields of every kind a PCD can hold: x y z as float32 / float64, intensity as uint8, a 3-value field
        /// between them, ring as uint16, t as float64 and a signed 32-bit field after them.
        struct OracleCloud
        {
            pcl::PCLPointCloud2 cloud;
            std::vector<Eigen::Vector3f> xyz;
            std::vector<float> intensity;
            std::vector<std::uint16_t> ring;
            std::vector<float> t;
        };

        void addField(pcl::PCLPointCloud2 &cloud, const std::string &name, std::uint8_t type, std::uint32_t count)
        {
            pcl::PCLPointField field;
            field.name = name;
            field.offset = cloud.point_step;
            field.datatype = type;
            field.count = count;
            cloud.fields.push_back(field);
            cloud.point_step += static_cast<std::uint32_t>(pcl::getFieldSize(type)) * count;
        }

        template <typename T>
        void put(pcl::PCLPointCloud2 &cloud, std::size_t point, std::size_t field, T value, std::size_t k = 0)
        {
            std::memcpy(&cloud.data[point * cloud.point_step + cloud.fields[field].offset + k * sizeof(T)], &value,
                        sizeof(T));
        }

        /// `width` x `height` points whose values are exact in a few decimal digits (ascii round-trips them),
        /// repeated every 8 points so that LZF finds back references to compress.
        OracleCloud oracleCloud(std::uint32_t width, std::uint32_t height)
        {
            OracleCloud oracle;
            pcl::PCLPointCloud2 &cloud = oracle.cloud;
            addField(cloud, "x", pcl::PCLPointField::FLOAT32, 1);
            addField(cloud, "normal", pcl::PCLPointField::FLOAT32, 3);
            addField(cloud, "y", pcl::PCLPointField::FLOAT64, 1);
            addField(cloud, "z", pcl::PCLPointField::FLOAT32, 1);
            addField(cloud, "intensity", pcl::PCLPointField::UINT8, 1);
            addField(cloud, "ring", pcl::PCLPointField::UINT16, 1);
            addField(cloud, "t", pcl::PCLPointField::FLOAT64, 1);
            addField(cloud, "label", pcl::PCLPointField::INT32, 1);
            cloud.width = width;
            cloud.height = height;
            cloud.row_step = cloud.point_step * width;
            cloud.data.assign(static_cast<std::size_t>(cloud.row_step) * height, 0);
            for (std::size_t i = 0; i < std::size_t{width} * height; ++i)
            {
                const float f = static_cast<float>(i % 8);
                const bool invalid = i % 8 == 5;
                const Eigen::Vector3f xyz(-2.5f + f, 0.25f * f, invalid ? std::numeric_limits<float>::quiet_NaN() : 1.5f);
                put(cloud, i, 0, xyz.x());
                for (std::size_t k = 0; k < 3; ++k)
                    put(cloud, i, 1, 9.0f, k);
                put(cloud, i, 2, static_cast<double>(xyz.y()));
                put(cloud, i, 3, xyz.z());
                put(cloud, i, 4, static_cast<std::uint8_t>(200 + i % 8));
                put(cloud, i, 5, static_cast<std::uint16_t>(i % 64));
                put(cloud, i, 6, 0.125 * static_cast<double>(i % 8));
                put(cloud, i, 7, static_cast<std::int32_t>(-7));
                if (invalid)
                    continue;
                oracle.xyz.push_back(xyz);
                oracle.intensity.push_back(static_cast<float>(200 + i % 8));
                oracle.ring.push_back(static_cast<std::uint16_t>(i % 64));
                oracle.t.push_back(0.125f * static_cast<float>(i % 8));
            }
            return oracle;
        }

        /// A one-frame drive whose sweep is lidar/p.pcd, and that sweep's path.
        std::string pcdDrive(const TempDir &dir)
        {
            test::writeSmallDrive(dir, test::smallDriveYaml(), "stamp,lidar,camera_front,camera_left\n1,lidar/p.pcd,,\n");
            return dir.file("lidar/p.pcd");
        }

        void expectSameCloud(const PointCloud &read, const OracleCloud &oracle)
        {
            EXPECT_EQ(read.raw_point_count, std::size_t{oracle.cloud.width} * oracle.cloud.height);
            EXPECT_EQ(read.skipped_non_finite, read.raw_point_count - oracle.xyz.size());
            ASSERT_EQ(read.xyz.size(), oracle.xyz.size());
            for (std::size_t i = 0; i < read.xyz.size(); ++i)
                ASSERT_EQ(read.xyz[i], oracle.xyz[i]) << "point " << i;
            EXPECT_EQ(read.intensity, oracle.intensity);
            EXPECT_EQ(read.ring, oracle.ring);
            EXPECT_EQ(read.t, oracle.t);
        }
    }  // namespace

    TEST(PcdReader, ReadsWhatPclWritesInEveryEncoding)
    {
        const OracleCloud oracle = oracleCloud(40, 3);  // an organised cloud of 120 points
        const Eigen::Vector4f origin = Eigen::Vector4f::Zero();
        const Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
        for (const char *encoding : {"ascii", "binary", "binary_compressed"})
        {
            SCOPED_TRACE(encoding);
            TempDir dir;
            const std::string path = pcdDrive(dir);
            pcl::PCDWriter writer;
            const std::string kind = encoding;
            const int result = kind == "ascii"    ? writer.writeASCII(path, oracle.cloud, origin, orientation, 8)
                               : kind == "binary" ? writer.writeBinary(path, oracle.cloud, origin, orientation)
                                                  : writer.writeBinaryCompressed(path, oracle.cloud, origin, orientation);
            ASSERT_EQ(result, 0);
            const Drive drive = Drive::open(dir.str());
            EXPECT_EQ(drive.sweepPointCount(drive.frames()[0]), 120u);
            expectSameCloud(drive.loadSweep(drive.frames()[0]), oracle);
        }
    }

    TEST(PcdReader, CompressedDataWithLongBackReferences)
    {
        // 2,000 identical points: PCL's LZF writes back references of the longest kind (length byte 7 + extra).
        OracleCloud oracle = oracleCloud(2000, 1);
        const auto &cloud = oracle.cloud;
        pcl::PCLPointCloud2 same = cloud;
        for (std::size_t i = 1; i < 2000; ++i)
            std::memcpy(&same.data[i * same.point_step], &same.data[0], same.point_step);
        TempDir dir;
        const std::string path = pcdDrive(dir);
        ASSERT_EQ(pcl::PCDWriter().writeBinaryCompressed(path, same), 0);
        const std::uintmax_t size = std::filesystem::file_size(path);
        EXPECT_LT(size, 2000u * same.point_step / 20);  // it did compress
        const Drive drive = Drive::open(dir.str());
        const PointCloud read = drive.loadSweep(drive.frames()[0]);
        ASSERT_EQ(read.size(), 2000u);
        for (std::size_t i = 0; i < 2000; ++i)
            ASSERT_EQ(read.xyz[i], oracle.xyz[0]) << "point " << i;
        EXPECT_EQ(read.ring, std::vector<std::uint16_t>(2000, 0));
    }

    TEST(PcdReader, MalformedBodiesAreNamed)
    {
        TempDir dir;
        const std::string path = pcdDrive(dir);
        const Drive drive = Drive::open(dir.str());
        const auto load = [&] { drive.loadSweep(drive.frames()[0]); };
        const std::string ascii = "FIELDS x y z ring\nSIZE 4 4 4 2\nTYPE F F F U\nWIDTH 2\nDATA ascii\n";
        test::writeText(path, ascii + "1 2 3 4\n5 6 7\n");
        expectInputError(load, {path, "data line 2 (point 1)", "fewer values"});
        test::writeText(path, ascii + "1 2 3 4 5\n5 6 7 8\n");
        expectInputError(load, {path, "data line 1 (point 0)", "more values"});
        test::writeText(path, ascii + "1 2 3 4\n5 6 x7 8\n");
        expectInputError(load, {path, "data line 2", "'x7' is not a value of field 'z'"});
        test::writeText(path, ascii + "1 2 3 70000\n5 6 7 8\n");  // past uint16
        expectInputError(load, {path, "'70000' is not a value of field 'ring'"});
        test::writeText(path, ascii + "1 2 3 -1\n5 6 7 8\n");
        expectInputError(load, {path, "'-1' is not a value of field 'ring'"});
        test::writeText(path, ascii + "1 2 3 4\n\n\n");
        expectInputError(load, {path, "holds 1 points, the header declares 2"});
        // A libFuzzer finding (tests/fuzz, pcd): after DATA ascii, a line "FIELDS0.5" made PCL 1.13's reader
        // allocate 100 TB (its ascii parser lost the fields). Here it is a data line that holds no number.
        test::writeText(path, "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
                              "COUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 /1 0 0 0\nPOINTS 2\nDATA ascii\n"
                              "FIELDS0.5\n4 5 nan 1\n");
        expectInputError(load, {path, "data line 1 (point 0)", "'FIELDS0.5' is not a value of field 'x'"});
        // Values as other tools write them: tabs, a '+', CRLF, nan / inf, blank lines between points.
        test::writeText(path, ascii + "+1\t2  3 4\r\n\n-inf nan 7 65535\n");
        const PointCloud read = drive.loadSweep(drive.frames()[0]);
        EXPECT_EQ(read.size(), 1u);
        EXPECT_EQ(read.skipped_non_finite, 1u);
        EXPECT_EQ(read.ring, std::vector<std::uint16_t>{4});

        // binary_compressed: LZF that reaches before its output's start, or unpacks to another size.
        const std::string compressed_header = "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA binary_compressed\n";
        const auto write_compressed = [&](std::vector<unsigned char> lzf, std::uint32_t unpacked) {
            std::string file = compressed_header;
            const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(lzf.size()), unpacked};
            file.append(reinterpret_cast<const char *>(sizes), sizeof(sizes));
            file.append(lzf.begin(), lzf.end());
            test::writeText(path, file);
        };
        write_compressed({0x20, 0x05, 0x00}, 12);  // a back reference as the first thing: nothing to refer to
        expectInputError(load, {path, "compressed point data is malformed (LZF)"});
        write_compressed({0x03, 1, 2, 3, 4, 0x20}, 12);  // a back reference cut off
        expectInputError(load, {path, "malformed (LZF)"});
        write_compressed({0x03, 1, 2, 3, 4}, 12);  // 4 of the 12 bytes
        expectInputError(load, {path, "malformed (LZF)"});
        write_compressed({0x03, 1, 2, 3, 4, 0xe0, 0x00, 0x03}, 12);  // a back reference past the 12 bytes
        expectInputError(load, {path, "malformed (LZF)"});
        write_compressed({0x03, 0, 0, 0x80, 0x3f, 0xc0, 0x03}, 12);  // 1.0f, then 8 bytes copied from 4 back
        EXPECT_EQ(drive.loadSweep(drive.frames()[0]).xyz.at(0), Eigen::Vector3f(1, 1, 1));
        write_compressed({0x00, 0x00}, 1u << 30);  // a 2-byte stream cannot unpack to 1 GiB: refused first
        expectInputError(load, {path, "more than LZF can"});
    }

    TEST(PcdReader, DeclaredDataBeyondTheLimitIsRefusedBeforeAllocation)
    {
        TempDir dir;
        const std::string path = pcdDrive(dir);
        const Drive drive = Drive::open(dir.str());
        // 10^7 points of 65,000 bytes: within the point-count and point-size limits, 650 GB in all.
        test::writeText(path, "FIELDS x y z pad\nSIZE 4 4 4 1\nTYPE F F F U\nCOUNT 1 1 1 64988\nWIDTH 10000000\n"
                              "DATA binary\n");
        expectInputError([&] { drive.loadSweep(drive.frames()[0]); }, {path, "kMaxSweepDataBytes"});
    }
}  // namespace trav::drive
