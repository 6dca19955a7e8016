// A simulated drive becomes a dataset: every frame's BEV and labels on disk, an index that reads back, the
// labels as precise as issue 3 requires against the simulator's ground truth, and clear errors.
#include "trav/core/Error.h"
#include "trav/dataset/BevDataset.h"
#include "trav/sim/Simulation.h"

#include "TempDir.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <memory>

namespace trav::dataset
{
    namespace
    {
        namespace fs = std::filesystem;
        using test::TempDir;

        /// One simulated drive shared by the tests of the suite (simulating takes a few seconds).
        class BevDatasetTest : public ::testing::Test
        {
        protected:
            static void SetUpTestSuite()
            {
                folder_ = std::make_unique<TempDir>();
                sim::SimulationOptions options;
                options.scenario = sim::Scenario::OffroadSummer;
                options.seed = 3;
                options.frames = 12;
                sim::simulateDrive(options, folder_->file("drive"));
            }
            static void TearDownTestSuite()
            {
                folder_.reset();
            }
            static drive::Drive simulatedDrive()
            {
                return drive::Drive::open(folder_->file("drive"));
            }

        private:
            static std::unique_ptr<TempDir> folder_;
        };
        std::unique_ptr<TempDir> BevDatasetTest::folder_;

        void writeText(const std::string &path, const std::string &text)
        {
            std::ofstream(path) << text;
        }

        TEST_F(BevDatasetTest, WritesEveryFrameAndAnIndexThatReadsBack)
        {
            const drive::Drive drive = simulatedDrive();
            const TempDir out;
            std::size_t observed = 0;
            const DatasetSummary summary = buildDataset(
                drive, out.file("data"), {}, [&](std::size_t index, std::size_t count, const FrameProducts &products) {
                    EXPECT_EQ(count, drive.frames().size());
                    EXPECT_EQ(products.frame.stem, drive.frames()[index].stem);
                    EXPECT_FALSE(products.truth.empty());
                    ++observed;
                });
            ASSERT_EQ(summary.frames.size(), drive.frames().size());
            EXPECT_EQ(observed, drive.frames().size());
            EXPECT_EQ(summary.truth, TruthSource::BevImages);

            const std::vector<IndexRow> index = readIndex(out.file("data"));
            ASSERT_EQ(index.size(), drive.frames().size());
            for (std::size_t i = 0; i < index.size(); ++i)
            {
                const drive::Frame &frame = drive.frames()[i];
                EXPECT_EQ(index[i].stem, frame.stem);
                EXPECT_EQ(index[i].stamp_text, frame.stamp_text);
                EXPECT_TRUE(index[i].has_pose);
                for (const char *folder : {"bev_rgb", "bev_geom", "labels"})
                    EXPECT_TRUE(fs::exists(fs::path(out.file("data")) / folder / (frame.stem + ".png"))) << folder;
                const cv::Mat labels =
                    cv::imread(out.file("data/labels/" + frame.stem + ".png"), cv::IMREAD_UNCHANGED);
                ASSERT_EQ(labels.type(), CV_8UC1);
                EXPECT_EQ(labels.rows, 300);
                EXPECT_EQ(static_cast<std::size_t>(cv::countNonZero(labels == 255)), summary.frames[i].traversable_cells);
                EXPECT_EQ(static_cast<std::size_t>(cv::countNonZero(labels == 0)),
                          summary.frames[i].non_traversable_cells);
            }

            std::ifstream json_file(out.file("data/dataset.json"));
            const nlohmann::json json = nlohmann::json::parse(json_file);
            EXPECT_EQ(json.at("format"), kDatasetFormat);
            EXPECT_EQ(json.at("frames"), drive.frames().size());
            EXPECT_EQ(json.at("truth"), "gt");
            EXPECT_EQ(json.at("label_precision").at("traversable").at("labelled"), summary.total.traversable.labelled);
            // Coverage: the mean over the frames of observed cells / BEV cells, the cells counted from the files.
            double coverage = 0.0;
            for (const drive::Frame &frame : drive.frames())
            {
                const cv::Mat geom = cv::imread(out.file("data/bev_geom/" + frame.stem + ".png"), cv::IMREAD_UNCHANGED);
                std::size_t seen = 0;
                for (int r = 0; r < geom.rows; ++r)
                    for (int c = 0; c < geom.cols; ++c)
                        seen += (geom.at<cv::Vec<std::uint16_t, 4>>(r, c)[3] & 0x8000) != 0 ? 1 : 0;
                coverage += static_cast<double>(seen) / (300.0 * 300.0 * static_cast<double>(drive.frames().size()));
            }
            EXPECT_GT(coverage, 0.0);
            EXPECT_NEAR(json.at("coverage").at("mean").get<double>(), coverage, 1e-12);
        }

        TEST_F(BevDatasetTest, LabelsOfAnOffroadDriveMeetThePrecisionTargets)
        {
            const drive::Drive drive = simulatedDrive();
            const TempDir out;
            const DatasetSummary summary = buildDataset(drive, out.file("data"));
            const labels::LabelScores &total = summary.total;
            std::cout << "offroad-summer seed 3, 12 frames: " << total.summary() << "\n";
            EXPECT_GE(total.traversable.labelled, 300u);  // wheel tracks in observed cells: ~30 a frame at the start
            EXPECT_GE(total.non_traversable.labelled, 100u);
            EXPECT_GE(total.traversable.precision(), 0.99);
            EXPECT_GE(total.non_traversable.precision(), 0.97);
        }

        TEST_F(BevDatasetTest, RefusesAFolderInUseUnlessOverwriting)
        {
            const drive::Drive drive = simulatedDrive();
            const TempDir out;
            writeText(out.file("notes.txt"), "mine");
            EXPECT_THROW(buildDataset(drive, out.str()), InputError);
            DatasetOptions overwrite;
            overwrite.overwrite = true;
            EXPECT_THROW(buildDataset(drive, out.str(), overwrite), InputError);  // notes.txt is not a dataset's
            EXPECT_TRUE(fs::exists(out.file("notes.txt")));

            const TempDir again;
            buildDataset(drive, again.str());
            EXPECT_THROW(buildDataset(drive, again.str()), InputError);
            EXPECT_EQ(buildDataset(drive, again.str(), overwrite).frames.size(), drive.frames().size());
        }

        TEST_F(BevDatasetTest, RejectsBadOptions)
        {
            DatasetOptions options;
            options.bev.cols = 200;
            EXPECT_NE(options.validate().find("square"), std::string::npos);
            options = {};
            options.bev.resolution = -1.0;
            EXPECT_EQ(options.validate().rfind("bev.", 0), 0u) << options.validate();
            const drive::Drive drive = simulatedDrive();
            const TempDir out;
            EXPECT_THROW(buildDataset(drive, out.str(), options), InputError);
            EXPECT_TRUE(out.entries().empty());
        }

        TEST(DatasetIndex, ErrorsNameTheFileAndLine)
        {
            const TempDir dir;
            const auto message = [&] {
                try
                {
                    readIndex(dir.str());
                }
                catch (const InputError &e)
                {
                    return std::string(e.what());
                }
                return std::string("no error");
            };
            EXPECT_NE(message().find("index.csv"), std::string::npos);
            writeText(dir.file("index.csv"), "name,stamp\na,1\n");
            EXPECT_NE(message().find("line 1"), std::string::npos);
            writeText(dir.file("index.csv"), "stem,stamp,has_pose\na,1,1\nb,2\n");
            EXPECT_NE(message().find("line 3"), std::string::npos);
            writeText(dir.file("index.csv"), "stamp,stem,extra\n1.5,a,x\n\n2.5,b,y\n");
            const std::vector<IndexRow> rows = readIndex(dir.str());
            ASSERT_EQ(rows.size(), 2u);
            EXPECT_EQ(rows[1].stem, "b");
            EXPECT_EQ(rows[1].stamp_text, "2.5");
            EXPECT_FALSE(rows[1].has_pose);
        }
    }  // namespace
}  // namespace trav::dataset
