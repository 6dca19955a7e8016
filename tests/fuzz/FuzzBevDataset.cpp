// libFuzzer: one file of a `trav bev` dataset folder as training reads it (TRAV_FUZZ_BEV_FILE: index.csv,
// bev_rgb/000000.png, bev_geom/000000.png or labels/000000.png), the others valid; the dataset is opened
// (learning::BevDataset, a 32 x 32 RGB + geometry network) and its first frame loaded.
#include "FuzzInput.h"
#include "trav/learning/BevDataset.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <vector>

namespace
{
    constexpr int kCells = 32;

    std::string png(const cv::Mat &image)
    {
        std::vector<std::uint8_t> bytes;
        cv::imencode(".png", image, bytes);
        return std::string(bytes.begin(), bytes.end());
    }

    /// Valid companions: an observed, coloured flat BEV with a traversable square in an unlabelled field.
    struct Companions
    {
        std::string rgb = png(cv::Mat(kCells, kCells, CV_8UC3, cv::Scalar(40, 90, 60)));
        std::string geom = png(cv::Mat(kCells, kCells, CV_16UC4, cv::Scalar(32768, 32768, 32768, 0xC000 | 3)));
        std::string labels = [] {
            cv::Mat label(kCells, kCells, CV_8UC1, cv::Scalar(128));
            label(cv::Rect(8, 8, 8, 8)).setTo(255);
            return png(label);
        }();
    };
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    const std::string fuzzed = TRAV_FUZZ_BEV_FILE;
    static const bool companions_written = [] {  // the loader never changes them: once per process
        const Companions companions;
        trav::fuzz::writeText("bev/index.csv", "stem,stamp,traversable_cells\n000000,0.0,64\n000001,0.1,64\n");
        for (const char *stem : {"000000", "000001"})
        {
            trav::fuzz::writeText(std::string("bev/bev_rgb/") + stem + ".png", companions.rgb);
            trav::fuzz::writeText(std::string("bev/bev_geom/") + stem + ".png", companions.geom);
            trav::fuzz::writeText(std::string("bev/labels/") + stem + ".png", companions.labels);
        }
        return true;
    }();
    (void)companions_written;
    trav::fuzz::writeFile("bev/" + fuzzed, data, size);
    trav::learning::NetworkConfig config;
    config.channels = trav::learning::InputChannels::RgbAndGeometry;
    config.bev_rows = kCells;
    config.bev_cols = kCells;
    const std::string folder = (trav::fuzz::scratch() / "bev").string();
    return trav::fuzz::expectOnlyInputErrors([&] {
        const trav::learning::BevDataset dataset({folder}, config);
        dataset.load(0);
        dataset.splitByTime(0.6, 0.1);
    });
}
