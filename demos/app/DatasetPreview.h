#pragma once
/// \file
/// \brief The picture of a BEV dataset a person looks at: a few frames, each a row of camera image, BEV
/// colour, BEV height, self-supervised labels and ground truth side by side.

#include "trav/dataset/BevDataset.h"

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace trav::app
{
    /// \brief Collects preview rows while trav::dataset::buildDataset() runs (pass observer() to it), then
    /// writes the montage.
    class DatasetPreview
    {
    public:
        /// \param frame_count the drive's frames \param rows how many frames to show, evenly spaced (>= 1)
        DatasetPreview(std::size_t frame_count, std::size_t rows);

        /// \brief The observer that draws the chosen frames; `camera` is the camera shown (empty: the first
        /// image the frame has).
        dataset::FrameObserver observer(std::string camera = {});
        /// \brief Writes the montage PNG atomically (a titled header row, then one row per chosen frame).
        /// \throws InputError when nothing was collected or the file cannot be written.
        void save(const std::string &path) const;

        /// \brief Label / truth colours: traversable green, non-traversable red, unlabelled grey, unobserved
        /// black (when `observed` is given).
        static cv::Mat colourLabels(const cv::Mat &labels, const cv::Mat &observed = cv::Mat());
        /// \brief height_max of observed cells from blue (<= -0.5 m) to red (>= 2 m), unobserved black.
        static cv::Mat colourHeight(const cv::Mat &height_max, const cv::Mat &observed);

    private:
        void addRow(const dataset::FrameProducts &products, const cv::Mat &camera_image);

        std::vector<std::size_t> chosen_;
        std::vector<cv::Mat> rows_;
        int tile_ = 300;  ///< [px] tile height (the standard BEV's rows)
    };
}  // namespace trav::app
