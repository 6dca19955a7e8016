// The BEV folder reader: index.csv by header name, the bev_geom decode, clear errors, the time split.
#include "trav/learning/BevDataset.h"

#include "SyntheticBevData.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace trav::learning
{
    namespace
    {
        namespace fs = std::filesystem;

        NetworkConfig config(int size, InputChannels channels = InputChannels::Rgb)
        {
            NetworkConfig c;
            c.bev_rows = size;
            c.bev_cols = size;
            c.channels = channels;
            return c;
        }

        std::string messageOf(const BevDataset &data, std::size_t index)
        {
            try
            {
                data.load(index);
            }
            catch (const InputError &e)
            {
                return e.what();
            }
            return "(no InputError)";
        }
    }  // namespace

    TEST(BevDataset, ReadsFramesAndDecodesGeometry)
    {
        const std::string dir = test::writeSyntheticBevFolder(test::freshDir("dataset_read"), 5, 16, 1);
        // One known cell: BGR (10, 20, 30); heights max 1.5 m, min -0.25 m, mean 0.5 m; observed, not coloured,
        // density 7.
        cv::Mat rgb = cv::imread(dir + "/bev_rgb/000002.png", cv::IMREAD_UNCHANGED);
        rgb.at<cv::Vec3b>(3, 4) = {10, 20, 30};
        cv::imwrite(dir + "/bev_rgb/000002.png", rgb);
        cv::Mat geom = cv::imread(dir + "/bev_geom/000002.png", cv::IMREAD_UNCHANGED);
        geom.at<cv::Vec<std::uint16_t, 4>>(3, 4) = {32768 + 500, 32768 - 250, 32768 + 1500, 0x8000 | 7};
        cv::imwrite(dir + "/bev_geom/000002.png", geom);

        const BevDataset data({dir}, config(16, InputChannels::RgbAndGeometry));
        ASSERT_EQ(data.size(), 5u);
        EXPECT_EQ(data.frame(2).stem, "000002");
        EXPECT_DOUBLE_EQ(data.frame(2).stamp, 0.2);
        const BevSample s = data.load(2);
        ASSERT_EQ(s.input.sizes(), (at::IntArrayRef{9, 16, 16}));
        const auto at = [&](int c) { return s.input[c][3][4].item<float>(); };
        EXPECT_FLOAT_EQ(at(0), 30.0f / 255.0f);  // R (OpenCV's channel 2)
        EXPECT_FLOAT_EQ(at(2), 10.0f / 255.0f);  // B
        EXPECT_FLOAT_EQ(at(3), 1.5f);             // height_max = PNG R = OpenCV channel 2
        EXPECT_FLOAT_EQ(at(4), -0.25f);
        EXPECT_FLOAT_EQ(at(5), 0.5f);
        EXPECT_FLOAT_EQ(at(6), std::log1p(7.0f));
        EXPECT_EQ(at(7), 1.0f);
        EXPECT_EQ(at(8), 0.0f);
        EXPECT_EQ(s.label.sizes(), (at::IntArrayRef{16, 16}));
        fs::remove_all(dir);
    }

    // The observed mask comes from bev_geom's flag whatever the input channels (eq. 9-11 use observed cells only).
    TEST(BevDataset, ReadsTheObservedMaskForEveryInputLayout)
    {
        const std::string dir = test::writeSyntheticBevFolder(test::freshDir("dataset_observed"), 3, 16, 1);
        cv::Mat geom = cv::imread(dir + "/bev_geom/000001.png", cv::IMREAD_UNCHANGED);
        geom.at<cv::Vec<std::uint16_t, 4>>(5, 6)[3] = 0x4000 | 3;  // coloured, density 3, not observed
        geom.at<cv::Vec<std::uint16_t, 4>>(7, 8)[3] = 0x8000;      // observed, nothing else
        cv::imwrite(dir + "/bev_geom/000001.png", geom);
        for (const InputChannels channels : {InputChannels::Rgb, InputChannels::RgbAndGeometry})
        {
            const BevSample s = BevDataset({dir}, config(16, channels)).load(1);
            ASSERT_EQ(s.observed.sizes(), (at::IntArrayRef{16, 16}));
            ASSERT_EQ(s.observed.scalar_type(), at::kBool);
            EXPECT_FALSE(s.observed[5][6].item<bool>());
            EXPECT_TRUE(s.observed[7][8].item<bool>());
            std::int64_t expected = 0;
            for (int r = 0; r < 16; ++r)
                for (int c = 0; c < 16; ++c)
                    expected += (geom.at<cv::Vec<std::uint16_t, 4>>(r, c)[3] & 0x8000) != 0 ? 1 : 0;
            EXPECT_EQ(s.observed.sum().item<std::int64_t>(), expected);
        }
        fs::remove_all(dir);
    }

    TEST(BevDataset, NamesTheFileOfEveryError)
    {
        const std::string dir = test::writeSyntheticBevFolder(test::freshDir("dataset_errors"), 4, 16, 2);
        fs::remove(dir + "/labels/000001.png");
        cv::imwrite(dir + "/bev_rgb/000002.png", cv::Mat(16, 16, CV_8UC1, cv::Scalar(3)));
        cv::imwrite(dir + "/labels/000003.png", cv::Mat(16, 16, CV_8UC1, cv::Scalar(7)));
        const BevDataset data({dir}, config(16));
        EXPECT_NE(messageOf(data, 1).find("labels/000001.png: file does not exist"), std::string::npos) << messageOf(data, 1);
        EXPECT_NE(messageOf(data, 2).find("bev_rgb/000002.png: must be 8-bit with 3 channel"), std::string::npos)
            << messageOf(data, 2);
        EXPECT_NE(messageOf(data, 3).find("labels/000003.png: value 7"), std::string::npos) << messageOf(data, 3);
        // A BEV configuration of another size.
        const BevDataset other({dir}, config(20));
        EXPECT_NE(messageOf(other, 0).find("is 16 x 16, the BEV configuration is 20 x 20"), std::string::npos);
        // index.csv problems.
        std::ofstream(dir + "/index.csv") << "stem,time\n000000,0\n";
        EXPECT_THROW(BevDataset({dir}, config(16)), InputError);
        std::ofstream(dir + "/index.csv") << "stem,stamp\n000000,zero\n";
        EXPECT_THROW(BevDataset({dir}, config(16)), InputError);
        EXPECT_THROW(BevDataset({dir + "/nothing"}, config(16)), InputError);
        fs::remove_all(dir);
    }

    TEST(BevDataset, SplitsEachFolderSixtyFortyInTimeOrder)
    {
        const std::string a = test::writeSyntheticBevFolder(test::freshDir("split_a"), 10, 8, 3);
        const std::string b = test::writeSyntheticBevFolder(test::freshDir("split_b"), 5, 8, 4);
        // Folder b's rows out of time order: the split goes by stamp, not by row.
        std::ofstream(b + "/index.csv") << "stamp,stem\n0.4,000004\n0.0,000000\n0.3,000003\n0.1,000001\n0.2,000002\n";
        const BevDataset data({a, b}, config(8));
        const DatasetSplit split = data.splitByTime(0.6);
        ASSERT_EQ(split.train.size(), 6u + 3u);
        ASSERT_EQ(split.test.size(), 4u + 2u);
        for (std::size_t i = 0; i < 6; ++i)
            EXPECT_EQ(split.train[i], i);
        EXPECT_EQ(data.frame(split.train[6]).stem, "000000");
        EXPECT_EQ(data.frame(split.train[8]).stem, "000002");
        EXPECT_EQ(data.frame(split.test[4]).stem, "000003");
        EXPECT_THROW(data.splitByTime(1.0), InputError);

        // Validation: the last third of each folder's training part (6 -> 2, 3 -> 1), the test part unchanged.
        const DatasetSplit held_out = data.splitByTime(0.6, 1.0 / 3.0);
        ASSERT_EQ(held_out.train.size(), 4u + 2u);
        ASSERT_EQ(held_out.validation.size(), 2u + 1u);
        EXPECT_EQ(held_out.test, split.test);
        EXPECT_EQ(held_out.validation[0], 4u);
        EXPECT_EQ(held_out.validation[1], 5u);
        EXPECT_EQ(data.frame(held_out.validation[2]).stem, "000002");
        EXPECT_EQ(data.frame(held_out.train[5]).stem, "000001");
        EXPECT_TRUE(data.splitByTime(0.6).validation.empty());
        EXPECT_THROW(data.splitByTime(0.6, 1.0), InputError);
        EXPECT_THROW(data.splitByTime(0.6, -0.1), InputError);
        fs::remove_all(a);
        fs::remove_all(b);
    }
}  // namespace trav::learning
