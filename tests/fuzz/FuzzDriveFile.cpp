// libFuzzer: one file of a trav-drive/1 drive (TRAV_FUZZ_DRIVE_FILE: drive.yaml, frames.csv, poses.csv,
// lidar/000000.pcd / .bin, gt_points/000000.label or gt/000000.png), the others valid; the drive is opened and its
// first frame's sweep, point labels and ground truth read.
#include "FuzzInput.h"
#include "trav/drive/Drive.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <vector>

namespace
{
    /// A valid ground truth: the standard 300 x 300 BEV, all unknown (128), as PNG bytes.
    const std::string &groundTruthPng()
    {
        static const std::string png = [] {
            std::vector<std::uint8_t> bytes;
            cv::imencode(".png", cv::Mat(300, 300, CV_8UC1, cv::Scalar(128)), bytes);
            return std::string(bytes.begin(), bytes.end());
        }();
        return png;
    }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string fuzzed = TRAV_FUZZ_DRIVE_FILE;
    const bool pcd = fuzzed == "lidar/000000.pcd";
    static const bool companions_written = [&] {  // the loaders never change them: once per process
        trav::fuzz::writeText("drive/drive.yaml", trav::fuzz::driveYaml());
        trav::fuzz::writeText("drive/frames.csv", trav::fuzz::framesCsv(pcd ? fuzzed : "lidar/000000.bin"));
        trav::fuzz::writeText("drive/poses.csv", trav::fuzz::posesCsv());
        for (const char *stem : {"000000", "000001"})
        {
            // Two KITTI points a sweep, a label each.
            trav::fuzz::writeText(std::string("drive/lidar/") + stem + ".bin", std::string(32, '\0'));
            trav::fuzz::writeText(std::string("drive/gt_points/") + stem + ".label",
                                  std::string("\1\0\0\0\2\0\0\0", 8));
            trav::fuzz::writeText(std::string("drive/gt/") + stem + ".png", groundTruthPng());
        }
        return true;
    }();
    (void)companions_written;
    trav::fuzz::writeFile("drive/" + fuzzed, data, size);
    const std::string folder = (trav::fuzz::scratch() / "drive").string();
    return trav::fuzz::expectOnlyInputErrors([&] {
        const trav::drive::Drive drive = trav::drive::Drive::open(folder);
        drive.requireFrameFiles();
        if (drive.frames().empty())  // a header alone: a drive without frames, nothing to read
            return;
        const trav::drive::Frame &first = drive.frames().front();
        drive.loadSweep(first);
        drive.loadPointLabels(first);
        drive.loadGroundTruth(first);
    });
}
