#pragma once
/// \file
/// \brief Helpers of the trav::drive tests: a temporary folder, small files, a valid small drive written
/// by hand, and checks of InputError messages.

#include "TempDir.h"

#include "trav/core/Error.h"
#include "trav/drive/DriveSpec.h"
#include "trav/drive/PointCloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace trav::drive::test
{
    namespace fs = std::filesystem;

    /// \brief A fresh folder under the system's temp folder, removed with its contents at the end.
    using TempDir = trav::test::TempDir;

    /// \brief Every file below `folder`, relative to it, sorted.
    inline std::vector<std::string> filesBelow(const std::string &folder)
    {
        std::vector<std::string> names;
        for (const auto &entry : fs::recursive_directory_iterator(folder))
            if (entry.is_regular_file())
                names.push_back(fs::relative(entry.path(), folder).generic_string());
        std::sort(names.begin(), names.end());
        return names;
    }

    inline void writeText(const std::string &path, const std::string &text)
    {
        fs::create_directories(fs::path(path).parent_path());
        std::ofstream out(path, std::ios::binary);
        out << text;
    }

    inline std::string readText(const std::string &path)
    {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }

    inline void writeBytes(const std::string &path, const void *data, std::size_t size)
    {
        fs::create_directories(fs::path(path).parent_path());
        std::ofstream out(path, std::ios::binary);
        out.write(static_cast<const char *>(data), static_cast<std::streamsize>(size));
    }

    /// \brief Writes floats as a KITTI .bin (x y z intensity per point).
    inline void writeKittiBin(const std::string &path, const std::vector<float> &values)
    {
        writeBytes(path, values.data(), values.size() * sizeof(float));
    }

    /// \brief Replaces the first occurrence of `from` in `text` by `to`; fails the test when absent.
    inline std::string replaced(std::string text, const std::string &from, const std::string &to)
    {
        const std::size_t at = text.find(from);
        if (at == std::string::npos)
        {
            ADD_FAILURE() << "'" << from << "' not in the text";
            return text;
        }
        return text.replace(at, from.size(), to);
    }

    /// \brief Expects `call` to throw InputError whose message contains every one of `parts`.
    inline void expectInputError(const std::function<void()> &call, std::initializer_list<std::string> parts)
    {
        try
        {
            call();
            ADD_FAILURE() << "expected an InputError";
        }
        catch (const InputError &e)
        {
            const std::string message = e.what();
            for (const std::string &part : parts)
                EXPECT_NE(message.find(part), std::string::npos) << "message '" << message << "' lacks '" << part << "'";
        }
    }

    /// \brief drive.yaml of a small hand-written drive: one plumb_bob camera 'front' (8 x 6 px), one
    /// pinhole camera 'left' (4 x 3 px), gt and point labels.
    inline std::string smallDriveYaml()
    {
        return "format: trav-drive/1\n"
               "name: small\n"
               "vehicle:\n"
               "  wheelbase: 2.5\n"
               "  track_width: 1.5\n"
               "  wheel_width: 0.25\n"
               "  length: 4.0\n"
               "  width: 1.8\n"
               "  min_turning_radius: 4.5\n"
               "lidar:\n"
               "  folder: lidar\n"
               "  T_vehicle_lidar: [1, 0, 0, 0.5,  0, 1, 0, 0,  0, 0, 1, 1.8,  0, 0, 0, 1]\n"
               "cameras:\n"
               "  - name: front\n"
               "    folder: camera_front\n"
               "    width: 8\n"
               "    height: 6\n"
               "    K: [10, 0, 3.5, 0, 10, 2.5, 0, 0, 1]\n"
               "    distortion_model: plumb_bob\n"
               "    distortion: [-0.1, 0.01, 0.001, -0.001, 0.0]\n"
               "    T_camera_lidar: [0, -1, 0, 0,  0, 0, -1, 0.1,  1, 0, 0, -0.2,  0, 0, 0, 1]\n"
               "  - name: left\n"
               "    folder: camera_left\n"
               "    width: 4\n"
               "    height: 3\n"
               "    K: [5, 0, 1.5, 0, 5, 1, 0, 0, 1]\n"
               "    distortion_model: none\n"
               "    T_camera_lidar: [1, 0, 0, 0,  0, 0, -1, 0,  0, 1, 0, 0,  0, 0, 0, 1]\n"
               "frames: frames.csv\n"
               "poses: poses.csv\n"
               "gt:\n"
               "  folder: gt\n"
               "point_labels:\n"
               "  folder: gt_points\n"
               "  traversable: [1, 3]\n"
               "  non_traversable: [4]\n"
               "  names: {1: dirt, 3: grass, 4: tree}\n";
    }

    inline std::string smallFramesCsv()
    {
        return "stamp,lidar,camera_front,camera_left\n"
               "100.000000001,lidar/a.bin,camera_front/a.png,camera_left/a.png\n"
               "100.5,lidar/b.bin,camera_front/b.png,\n"
               "101.25,lidar/c.bin,,\n";
    }

    inline std::string smallPosesCsv()
    {
        return "stamp,T00,T01,T02,T03,T10,T11,T12,T13,T20,T21,T22,T23\n"
               "100,1,0,0,0,0,1,0,0,0,0,1,0\n"
               "100.4,1,0,0,1,0,1,0,0,0,0,1,0\n"
               "101,1,0,0,2,0,1,0,0,0,0,1,0\n";
    }

    /// \brief Writes the small drive's text files and (empty) folders; sweeps and images are up to the test.
    inline void writeSmallDrive(const TempDir &dir, const std::string &yaml = smallDriveYaml(),
                                const std::string &frames = smallFramesCsv(), const std::string &poses = smallPosesCsv())
    {
        writeText(dir.file("drive.yaml"), yaml);
        writeText(dir.file("frames.csv"), frames);
        writeText(dir.file("poses.csv"), poses);
        for (const char *folder : {"lidar", "camera_front", "camera_left", "gt", "gt_points"})
            fs::create_directories(dir.file(folder));
    }

    /// \brief A cloud of `n` finite points with intensity (and ring and t when asked).
    inline PointCloud syntheticCloud(std::size_t n, bool with_ring_and_t = false)
    {
        PointCloud cloud;
        for (std::size_t i = 0; i < n; ++i)
        {
            const float f = static_cast<float>(i);
            cloud.xyz.emplace_back(0.5f * f + 0.125f, -0.25f * f, 0.0625f * f - 1.0f);
            cloud.intensity.push_back(f / 3.0f);
            if (with_ring_and_t)
            {
                cloud.ring.push_back(static_cast<std::uint16_t>(i % 64));
                cloud.t.push_back(1e-5f * f);
            }
        }
        return cloud;
    }

    /// \brief The shared/data folder; empty when absent.
    inline std::string sharedDataDir()
    {
#ifdef TRAV_SHARED_DATA_DIR
        std::error_code error;
        if (fs::is_directory(TRAV_SHARED_DATA_DIR, error))
            return TRAV_SHARED_DATA_DIR;
#endif
        return "";
    }
}  // namespace trav::drive::test
