#pragma once
/// \file
/// \brief Region masks for the V-STRONG baseline (Jung et al. 2024, the method paper's Table I): V-STRONG takes
/// SAM's masks so that the pixels of a region the vehicle drove on are positives and never negatives. SAM is not
/// available here; SLIC superpixels of the BEV colour (OpenCV ximgproc, Achanta et al. 2012) stand in for its
/// masks. Documented substitute: SLIC regions are smaller and follow colour only, so one SAM mask is several
/// regions here.

#include <ATen/core/Tensor.h>
#include <opencv2/core.hpp>

#include <string>

namespace trav::learning
{
    /// \brief How the BEV is cut into regions.
    struct RegionMaskOptions
    {
        int region_size = 10;        ///< SLIC's average superpixel edge [cells], >= 2
        double ruler = 10.0;         ///< SLIC compactness, > 0
        int iterations = 5;          ///< SLIC iterations, >= 1
        std::string validate() const;
    };

    /// \brief SLIC regions of a BEV colour image (CV_8UC3): CV_32S region id per cell, -1 where `coloured`
    /// (CV_8UC1, non-zero = the cell has a colour) is 0. Deterministic.
    /// \throws InputError for invalid options or images of other types / sizes.
    cv::Mat bevRegions(const cv::Mat &colour, const cv::Mat &coloured, const RegionMaskOptions &options);

    /// \brief V-STRONG's training labels from the self-supervised ones: every region (bevRegions()) that holds a
    /// traversable label (255) becomes 255, every other region 0, cells without colour 128 (not sampled).
    /// Non-traversable labels (LiDAR obstacles) are ignored: V-STRONG learns from the trajectory only.
    /// \param rgb [3, H, W] float, R, G, B in [0, 1] (0 = no colour); \param label [H, W] uint8 (BevDataset.h)
    /// \return [H, W] uint8. \throws InputError for wrong shapes.
    at::Tensor regionLabels(const at::Tensor &rgb, const at::Tensor &label, const RegionMaskOptions &options);
}  // namespace trav::learning
