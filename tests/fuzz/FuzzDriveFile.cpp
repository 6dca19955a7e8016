// libFuzzer: one file of a trav-drive/1 drive (TRAV_FUZZ_DRIVE_FILE: drive.yaml, frames.csv, poses.csv or
// lidar/000000.pcd / .bin), the others valid; the drive is opened and its first sweep read.
#include "FuzzInput.h"
#include "trav/drive/Drive.h"

#include <filesystem>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string fuzzed = TRAV_FUZZ_DRIVE_FILE;
    const bool pcd = fuzzed == "lidar/000000.pcd";
    trav::fuzz::writeText("drive/drive.yaml", trav::fuzz::driveYaml());
    trav::fuzz::writeText("drive/frames.csv", trav::fuzz::framesCsv(pcd ? fuzzed : "lidar/000000.bin"));
    trav::fuzz::writeText("drive/poses.csv", trav::fuzz::posesCsv());
    trav::fuzz::writeText("drive/lidar/000000.bin", std::string(32, '\0'));
    trav::fuzz::writeText("drive/lidar/000001.bin", std::string(32, '\0'));
    trav::fuzz::writeFile("drive/" + fuzzed, data, size);
    const std::string folder = (trav::fuzz::scratch() / "drive").string();
    return trav::fuzz::expectOnlyInputErrors([&] {
        const trav::drive::Drive drive = trav::drive::Drive::open(folder);
        drive.requireFrameFiles();
        drive.loadSweep(drive.frames().front());
    });
}
