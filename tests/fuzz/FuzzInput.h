#pragma once
// What every libFuzzer harness of trav shares: the loaders read files, so each input is written to a file in a
// per-process scratch folder (beside fixed valid companions when a loader reads several files), and the loader
// runs on it. A trav::InputError is the expected answer to a bad input; anything else (another exception, a
// crash, a sanitizer report, a hang, a huge allocation) is a finding.
#include "trav/core/Error.h"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace trav::fuzz
{
    /// The scratch folder of this process: <shm or tmp>/trav-fuzz-<pid>, created once and removed at exit. In
    /// /dev/shm where there is one: every execution writes its input there, and a disk halves the rate.
    inline const std::filesystem::path &scratch()
    {
        struct Folder
        {
            std::filesystem::path path;
            Folder()
            {
                std::error_code error;
                const std::filesystem::path shm = "/dev/shm";
                const std::filesystem::path base =
                    std::filesystem::is_directory(shm, error) ? shm : std::filesystem::temp_directory_path();
                path = base / ("trav-fuzz-" + std::to_string(::getpid()));
                std::filesystem::create_directories(path);
            }
            ~Folder()
            {
                std::error_code error;
                std::filesystem::remove_all(path, error);
            }
        };
        static const Folder folder;
        return folder.path;
    }

    /// Writes `size` bytes to scratch()/name (creating its folders) and returns the path.
    inline std::string writeFile(const std::string &name, const std::uint8_t *data, std::size_t size)
    {
        const std::filesystem::path path = scratch() / name;
        std::error_code error;
        if (!std::filesystem::is_directory(path.parent_path(), error))
            std::filesystem::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char *>(data),
                                                                      static_cast<std::streamsize>(size));
        return path.string();
    }

    inline std::string writeText(const std::string &name, const std::string &text)
    {
        return writeFile(name, reinterpret_cast<const std::uint8_t *>(text.data()), text.size());
    }

    /// Runs `load`; a bad input must end in InputError, nothing else.
    template <typename Load>
    int expectOnlyInputErrors(Load &&load)
    {
        try
        {
            load();
        }
        catch (const InputError &)
        {
        }
        return 0;
    }

    /// A valid 4 x 4 8-bit PGM, the image companion of map YAML inputs.
    inline const std::string &tinyPgm()
    {
        static const std::string pgm = "P5 4 4 255\n" + std::string(16, '\xfe');
        return pgm;
    }

    /// A valid two-frame drive without sensors' data beside the fuzzed file: drive.yaml (with per-frame ground truth
    /// in gt/ and point labels in gt_points/), frames.csv, poses.csv.
    inline std::string driveYaml()
    {
        return "format: trav-drive/1\nname: fuzz\nvehicle:\n  wheelbase: 2.8\n  track_width: 1.6\n  wheel_width: 0.3\n"
               "  length: 4.5\n  width: 2\n  base_to_ground: 0\n  min_turning_radius: 5\nlidar:\n  folder: lidar\n"
               "  T_vehicle_lidar: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1.8, 0, 0, 0, 1]\ncameras: []\n"
               "frames: frames.csv\nposes: poses.csv\ngt:\n  folder: gt\npoint_labels:\n  folder: gt_points\n"
               "  traversable: [1]\n  non_traversable: [2]\n";
    }
    inline std::string framesCsv(const std::string &sweep = "lidar/000000.bin")
    {
        return "stamp,lidar\n0.0," + sweep + "\n0.1,lidar/000001.bin\n";
    }
    inline std::string posesCsv()
    {
        return "stamp,T00,T01,T02,T03,T10,T11,T12,T13,T20,T21,T22,T23\n0,1,0,0,0,0,1,0,0,0,0,1,0\n"
               "0.1,1,0,0,0.5,0,1,0,0,0,0,1,0\n";
    }
}  // namespace trav::fuzz
