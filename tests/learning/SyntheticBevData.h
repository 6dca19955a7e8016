#pragma once
/// \file
/// \brief Test support: a small procedurally generated BEV folder in the layout `trav bev` writes
/// (index.csv, bev_rgb/, bev_geom/, labels/), where colour alone does not separate the classes: every pixel
/// of either class takes its colour from the same palette; traversable ground is smooth (one palette colour
/// per patch, slight noise), non-traversable ground is a per-pixel random texture of the same palette.
/// Labels mark part of each class (wheel-track-like strip / obstacle cores), the rest is 128.

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace trav::learning::test
{
    inline std::string freshDir(const std::string &name)
    {
        const auto dir = std::filesystem::temp_directory_path() /
                         ("trav_learning_" + name + "_" + std::to_string(::getpid()));
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        return dir.string();
    }

    /// \brief Writes `frames` frames of size x size into `dir`; returns dir. Frame i has stamp 0.1 i [s].
    inline std::string writeSyntheticBevFolder(const std::string &dir, int frames, int size, std::uint32_t seed)
    {
        namespace fs = std::filesystem;
        for (const char *sub : {"bev_rgb", "bev_geom", "labels"})
            fs::create_directories(fs::path(dir) / sub);
        const cv::Vec3b palette[] = {{40, 90, 60}, {70, 140, 170}, {120, 120, 120}, {30, 60, 120}, {160, 180, 90}, {90, 40, 150}};
        std::mt19937 rng(seed);
        std::ofstream index(fs::path(dir) / "index.csv");
        index << "frame,stem,stamp,x,y\n";
        for (int f = 0; f < frames; ++f)
        {
            cv::Mat rgb(size, size, CV_8UC3), label(size, size, CV_8UC1, cv::Scalar(128));
            cv::Mat geom(size, size, CV_16UC4, cv::Scalar(32768, 32768, 32768, 0));
            // Non-traversable texture everywhere, then smooth traversable patches over it.
            for (int r = 0; r < size; ++r)
                for (int c = 0; c < size; ++c)
                    rgb.at<cv::Vec3b>(r, c) = palette[rng() % 6];
            cv::Mat truth(size, size, CV_8UC1, cv::Scalar(0));
            const int patches = 2 + static_cast<int>(rng() % 2);
            for (int p = 0; p < patches; ++p)
            {
                const int w = size / 4 + static_cast<int>(rng() % static_cast<unsigned>(size / 4));
                const int h = size / 3 + static_cast<int>(rng() % static_cast<unsigned>(size / 2));
                const int x = static_cast<int>(rng() % static_cast<unsigned>(size - w));
                const int y = static_cast<int>(rng() % static_cast<unsigned>(size - h));
                const cv::Vec3b colour = palette[rng() % 6];
                for (int r = y; r < y + h; ++r)
                    for (int c = x; c < x + w; ++c)
                    {
                        cv::Vec3b v = colour;
                        for (int k = 0; k < 3; ++k)
                            v[k] = cv::saturate_cast<std::uint8_t>(v[k] + static_cast<int>(rng() % 7) - 3);
                        rgb.at<cv::Vec3b>(r, c) = v;
                        truth.at<std::uint8_t>(r, c) = 255;
                    }
            }
            // Labels: traversable well inside patches (every 2nd row, like tracks), non-traversable away from them.
            for (int r = 2; r < size - 2; ++r)
                for (int c = 2; c < size - 2; ++c)
                {
                    const cv::Rect around(c - 2, r - 2, 5, 5);
                    double lo = 0, hi = 0;
                    cv::minMaxLoc(truth(around), &lo, &hi);
                    if (lo == 255 && r % 2 == 0)
                        label.at<std::uint8_t>(r, c) = 255;
                    else if (hi == 0 && c % 2 == 0)
                        label.at<std::uint8_t>(r, c) = 0;
                }
            for (int r = 0; r < size; ++r)
                for (int c = 0; c < size; ++c)
                {
                    const bool high = truth.at<std::uint8_t>(r, c) == 0;
                    const std::uint16_t h = static_cast<std::uint16_t>(32768 + (high ? 400 : 20));
                    geom.at<cv::Vec<std::uint16_t, 4>>(r, c) = {h, 32768, h, static_cast<std::uint16_t>(0xC000 | 5)};
                }
            char stem[32];
            std::snprintf(stem, sizeof stem, "%06d", f);
            const std::string file = std::string(stem) + ".png";
            cv::imwrite((fs::path(dir) / "bev_rgb" / file).string(), rgb);
            cv::imwrite((fs::path(dir) / "bev_geom" / file).string(), geom);
            cv::imwrite((fs::path(dir) / "labels" / file).string(), label);
            index << f << "," << stem << "," << 0.1 * f << ",0,0\n";
        }
        return dir;
    }
}  // namespace trav::learning::test
