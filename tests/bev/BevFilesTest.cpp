// bev_rgb / bev_geom files: lossless round trip (to the millimetre), the documented encoding, errors.
#include "trav/bev/BevFiles.h"

#include "BevTestSupport.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <random>

namespace trav::bev
{
    namespace
    {
        using test::expectInputError;
        using test::TempDir;

        /// A BEV with random values in every layer, in the ranges the files store.
        BevImage randomBev()
        {
            BevImage bev = BevImage::empty(BevGeometry::standard());
            std::mt19937 random(17);
            std::uniform_real_distribution<float> height(-3.0f, 12.0f);
            std::uniform_int_distribution<int> count(0, 400);
            std::uniform_int_distribution<int> byte(0, 255);
            for (int r = 0; r < 300; ++r)
                for (int c = 0; c < 300; ++c)
                {
                    if ((r * 7 + c * 13) % 5 == 0)
                        continue;  // unobserved
                    bev.observed.at<std::uint8_t>(r, c) = 255;
                    bev.density.at<float>(r, c) = static_cast<float>(1 + count(random));
                    bev.height_max.at<float>(r, c) = height(random);
                    bev.height_min.at<float>(r, c) = height(random);
                    bev.height_mean.at<float>(r, c) = height(random);
                    if ((r + c) % 3 == 0)
                        continue;  // no colour
                    bev.coloured.at<std::uint8_t>(r, c) = 255;
                    bev.rgb.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<std::uint8_t>(byte(random)),
                                                            static_cast<std::uint8_t>(byte(random)),
                                                            static_cast<std::uint8_t>(byte(random)));
                }
            return bev;
        }

        double maxDifference(const cv::Mat &a, const cv::Mat &b)
        {
            return cv::norm(a, b, cv::NORM_INF);
        }
    }  // namespace

    TEST(BevFiles, RoundTripIsLosslessToTheMillimetre)
    {
        const TempDir dir;
        const BevImage bev = randomBev();
        writeBevFrame(bev, dir.str(), "000104");
        EXPECT_TRUE(test::fs::is_regular_file(dir.file("bev_rgb/000104.png")));
        EXPECT_TRUE(test::fs::is_regular_file(dir.file("bev_geom/000104.png")));
        const BevImage back = readBevFrame(dir.str(), "000104");
        ASSERT_EQ(back.validate(), "");
        EXPECT_EQ(back.geometry, bev.geometry);
        EXPECT_EQ(maxDifference(back.rgb, bev.rgb), 0.0);
        EXPECT_EQ(maxDifference(back.observed, bev.observed), 0.0);
        EXPECT_EQ(maxDifference(back.coloured, bev.coloured), 0.0);
        EXPECT_EQ(maxDifference(back.density, bev.density), 0.0);
        EXPECT_LE(maxDifference(back.height_max, bev.height_max), 0.0005 + 1e-6);
        EXPECT_LE(maxDifference(back.height_min, bev.height_min), 0.0005 + 1e-6);
        EXPECT_LE(maxDifference(back.height_mean, bev.height_mean), 0.0005 + 1e-6);

        // Writing what was read gives the same files, bit for bit.
        const TempDir again;
        writeBevFrame(back, again.str(), "000104");
        const cv::Mat first = cv::imread(dir.file("bev_geom/000104.png"), cv::IMREAD_UNCHANGED);
        const cv::Mat second = cv::imread(again.file("bev_geom/000104.png"), cv::IMREAD_UNCHANGED);
        EXPECT_EQ(maxDifference(first, second), 0.0);
    }

    TEST(BevFiles, GeomPngFollowsTheDocumentedEncoding)
    {
        const TempDir dir;
        BevImage bev = BevImage::empty(BevGeometry::standard());
        bev.observed.at<std::uint8_t>(10, 20) = 255;
        bev.coloured.at<std::uint8_t>(10, 20) = 255;
        bev.density.at<float>(10, 20) = 37.0f;
        bev.height_max.at<float>(10, 20) = 1.2344f;
        bev.height_min.at<float>(10, 20) = -0.5f;
        bev.height_mean.at<float>(10, 20) = 40.0f;  // clamped to 32.767 m
        bev.observed.at<std::uint8_t>(11, 20) = 255;
        bev.density.at<float>(11, 20) = 20000.0f;  // clamped to 16383
        bev.rgb.at<cv::Vec3b>(10, 20) = cv::Vec3b(1, 2, 3);
        writeBevFrame(bev, dir.str(), "a");
        const cv::Mat geom = cv::imread(dir.file("bev_geom/a.png"), cv::IMREAD_UNCHANGED);
        ASSERT_EQ(geom.type(), CV_16UC4);
        const cv::Vec4w cell = geom.at<cv::Vec4w>(10, 20);  // OpenCV order: B, G, R, A
        EXPECT_EQ(cell[2], 32768 + 1234);  // PNG R: height_max in mm + 32768
        EXPECT_EQ(cell[1], 32768 - 500);   // PNG G: height_min
        EXPECT_EQ(cell[0], 65535);         // PNG B: height_mean, clamped
        EXPECT_EQ(cell[3], kGeomObservedBit | kGeomColouredBit | 37);
        EXPECT_EQ(geom.at<cv::Vec4w>(11, 20)[3], kGeomObservedBit | kGeomDensityMask);
        EXPECT_EQ(geom.at<cv::Vec4w>(0, 0), cv::Vec4w(32768, 32768, 32768, 0));  // unobserved: transparent
        const cv::Mat rgb = cv::imread(dir.file("bev_rgb/a.png"), cv::IMREAD_UNCHANGED);
        ASSERT_EQ(rgb.type(), CV_8UC3);
        EXPECT_EQ(rgb.at<cv::Vec3b>(10, 20), cv::Vec3b(1, 2, 3));
        const BevImage back = readBevFrame(dir.str(), "a");
        EXPECT_FLOAT_EQ(back.height_mean.at<float>(10, 20), 32.767f);
        EXPECT_EQ(back.density.at<float>(11, 20), 16383.0f);
    }

    TEST(BevFiles, WritesAtomicallyAndReplacesEarlierFiles)
    {
        const TempDir dir;
        BevImage bev = randomBev();
        writeBevFrame(bev, dir.str(), "f");
        bev.rgb.setTo(cv::Scalar(7, 7, 7));
        writeBevFrame(bev, dir.str(), "f");
        EXPECT_EQ(readBevFrame(dir.str(), "f").rgb.at<cv::Vec3b>(5, 5), cv::Vec3b(7, 7, 7));
        std::size_t files = 0;
        for (const auto &entry : test::fs::recursive_directory_iterator(dir.str()))
            files += entry.is_regular_file() ? 1 : 0;
        EXPECT_EQ(files, 2u) << "no temporary files are left behind";
    }

    TEST(BevFiles, BadInputIsAnInputErrorNamingTheFile)
    {
        const TempDir dir;
        const BevImage bev = randomBev();
        expectInputError([&] { writeBevFrame(bev, dir.str(), "../x"); }, {"stem '../x'"});
        expectInputError([&] { writeBevFrame(bev, dir.str(), ""); }, {"stem ''"});
        BevImage wrong = bev;
        wrong.density = cv::Mat::zeros(10, 10, CV_32F);
        expectInputError([&] { writeBevFrame(wrong, dir.str(), "w"); }, {"density"});
        expectInputError([&] { readBevFrame(dir.str(), "missing"); }, {"bev_rgb/missing.png", "missing"});

        writeBevFrame(bev, dir.str(), "g");
        cv::imwrite(dir.file("bev_geom/g.png"), cv::Mat::zeros(300, 300, CV_8UC1));
        expectInputError([&] { readBevFrame(dir.str(), "g"); }, {"bev_geom/g.png", "CV_16UC4", "CV_8UC1"});
        cv::imwrite(dir.file("bev_geom/g.png"), cv::Mat::zeros(200, 300, CV_16UC4));
        expectInputError([&] { readBevFrame(dir.str(), "g"); }, {"bev_geom/g.png", "300 x 200"});
        std::ofstream(dir.file("bev_rgb/g.png")) << "not a png";
        expectInputError([&] { readBevFrame(dir.str(), "g"); }, {"bev_rgb/g.png"});
        expectInputError([&] { readBevFrame(dir.str(), "g", 0.0); }, {"resolution"});
    }
}  // namespace trav::bev
