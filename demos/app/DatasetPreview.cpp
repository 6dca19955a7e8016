#include "DatasetPreview.h"

#include "MapRendering.h"

#include "trav/core/Error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace trav::app
{
    namespace
    {
        const cv::Vec3b kTraversable(60, 180, 60);
        const cv::Vec3b kNonTraversable(50, 50, 220);
        const cv::Vec3b kUnlabelled(128, 128, 128);
        constexpr int kHeaderPx = 28;
        const char *const kColumnTitles[] = {"camera", "BEV colour", "BEV height", "labels", "ground truth"};

        cv::Mat fitToHeight(const cv::Mat &image, int height)
        {
            cv::Mat resized;
            const double scale = static_cast<double>(height) / image.rows;
            cv::resize(image, resized, cv::Size(std::max(1, static_cast<int>(image.cols * scale + 0.5)), height), 0, 0,
                       cv::INTER_AREA);
            return resized;
        }

        cv::Mat blankTile(int width, int height, const std::string &text)
        {
            cv::Mat tile(height, width, CV_8UC3, cv::Scalar(40, 40, 40));
            cv::putText(tile, text, {10, height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(200, 200, 200), 1,
                        cv::LINE_AA);
            return tile;
        }

        void caption(cv::Mat &tile, const std::string &text)
        {
            cv::putText(tile, text, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
            cv::putText(tile, text, {6, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
        }
    }  // namespace

    DatasetPreview::DatasetPreview(std::size_t frame_count, std::size_t rows)
    {
        rows = std::max<std::size_t>(1, std::min(rows, frame_count));
        for (std::size_t i = 0; i < rows && frame_count > 0; ++i)
            chosen_.push_back(rows == 1 ? frame_count / 2 : i * (frame_count - 1) / (rows - 1));
    }

    dataset::FrameObserver DatasetPreview::observer(std::string camera)
    {
        return [this, camera](std::size_t index, std::size_t, const dataset::FrameProducts &products) {
            if (std::find(chosen_.begin(), chosen_.end(), index) == chosen_.end())
                return;
            cv::Mat image;
            const auto &files = products.frame.camera_files;
            const std::string shown = camera.empty() ? (files.empty() ? "" : files.begin()->first) : camera;
            if (products.camera_images.count(shown))
                image = products.camera_images.at(shown);
            addRow(products, image);
        };
    }

    cv::Mat DatasetPreview::colourLabels(const cv::Mat &labels, const cv::Mat &observed)
    {
        cv::Mat colour(labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
        for (int r = 0; r < labels.rows; ++r)
            for (int c = 0; c < labels.cols; ++c)
            {
                if (!observed.empty() && observed.at<std::uint8_t>(r, c) == 0)
                    continue;
                const std::uint8_t value = labels.at<std::uint8_t>(r, c);
                colour.at<cv::Vec3b>(r, c) = value == 255 ? kTraversable : value == 0 ? kNonTraversable : kUnlabelled;
            }
        return colour;
    }

    cv::Mat DatasetPreview::colourHeight(const cv::Mat &height_max, const cv::Mat &observed)
    {
        constexpr double kLow = -0.5, kHigh = 2.0;  // [m]
        cv::Mat scaled;
        height_max.convertTo(scaled, CV_8U, 255.0 / (kHigh - kLow), -kLow * 255.0 / (kHigh - kLow));
        cv::Mat colour;
        cv::applyColorMap(scaled, colour, cv::COLORMAP_JET);
        colour.setTo(cv::Scalar(0, 0, 0), observed == 0);
        return colour;
    }

    void DatasetPreview::addRow(const dataset::FrameProducts &products, const cv::Mat &camera_image)
    {
        const bev::BevImage &bev = products.bev;
        std::vector<cv::Mat> tiles;
        tiles.push_back(camera_image.empty() ? blankTile(tile_ * 4 / 3, tile_, "no camera image")
                                             : fitToHeight(camera_image, tile_));
        tiles.push_back(fitToHeight(bev.rgb, tile_));
        tiles.push_back(fitToHeight(colourHeight(bev.height_max, bev.observed), tile_));
        tiles.push_back(fitToHeight(colourLabels(products.labels.labels, bev.observed), tile_));
        tiles.push_back(products.truth.empty() ? blankTile(tile_, tile_, "no ground truth")
                                               : fitToHeight(colourLabels(products.truth), tile_));
        caption(tiles.front(), "frame " + products.frame.stem);
        const dataset::DatasetFrame &record = products.record;
        caption(tiles[3], std::to_string(record.traversable_cells) + " trav / " +
                              std::to_string(record.non_traversable_cells) + " obst");
        cv::Mat row;
        cv::hconcat(tiles, row);
        rows_.push_back(row);
    }

    void DatasetPreview::save(const std::string &path) const
    {
        if (rows_.empty())
            throw InputError(path + ": no frame to preview");
        int width = 0;
        for (const cv::Mat &row : rows_)
            width = std::max(width, row.cols);
        cv::Mat header(kHeaderPx, width, CV_8UC3, cv::Scalar(255, 255, 255));
        // Column titles over the first row's tiles (the camera tile's width varies with the camera).
        const int camera_width = rows_.front().cols - 4 * tile_;
        int x = 0;
        for (int column = 0; column < 5; ++column)
        {
            cv::putText(header, kColumnTitles[column], {x + 8, 19}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0),
                        1, cv::LINE_AA);
            x += column == 0 ? camera_width : tile_;
        }
        std::vector<cv::Mat> stack{header};
        for (const cv::Mat &row : rows_)
        {
            cv::Mat padded(row.rows, width, CV_8UC3, cv::Scalar(255, 255, 255));
            row.copyTo(padded(cv::Rect(0, 0, row.cols, row.rows)));
            stack.push_back(padded);
        }
        cv::Mat montage;
        cv::vconcat(stack, montage);
        writePngAtomically(path, montage);
    }
}  // namespace trav::app
