#include "trav/learning/RegionMasks.h"

#include "trav/learning/BevDataset.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/slic.hpp>

#include <algorithm>
#include <vector>

namespace trav::learning
{
    std::string RegionMaskOptions::validate() const
    {
        if (region_size < 2 || region_size > 10000)
            return "region_size: must be in [2, 10000] cells, got " + std::to_string(region_size);
        if (!(ruler > 0.0) || ruler > 1e4)
            return "ruler: must be in (0, 10000], got " + std::to_string(ruler);
        if (iterations < 1 || iterations > 1000)
            return "iterations: must be in [1, 1000], got " + std::to_string(iterations);
        return "";
    }

    cv::Mat bevRegions(const cv::Mat &colour, const cv::Mat &coloured, const RegionMaskOptions &options)
    {
        throwIfInvalid(options, "region masks");
        if (colour.type() != CV_8UC3 || coloured.type() != CV_8UC1 || colour.size() != coloured.size() || colour.empty())
            throw InputError("region masks: need a CV_8UC3 colour image and a CV_8UC1 mask of the same size");
        cv::Mat regions;
        if (cv::countNonZero(coloured) > 0)
        {
            cv::Mat lab;
            cv::cvtColor(colour, lab, cv::COLOR_BGR2Lab);
            // OpenCV's SLIC seeds no superpixel (and crashes) when the region is larger than the image.
            const int region_size = std::min(options.region_size, std::min(colour.rows, colour.cols));
            cv::Ptr<cv::ximgproc::SuperpixelSLIC> slic =
                cv::ximgproc::createSuperpixelSLIC(lab, cv::ximgproc::SLIC, region_size,
                                                   static_cast<float>(options.ruler));
            slic->iterate(options.iterations);
            slic->enforceLabelConnectivity();
            slic->getLabels(regions);
        }
        else
            regions = cv::Mat(colour.size(), CV_32S, cv::Scalar(-1));
        regions.setTo(-1, coloured == 0);
        return regions;
    }

    at::Tensor regionLabels(const at::Tensor &rgb, const at::Tensor &label, const RegionMaskOptions &options)
    {
        if (rgb.dim() != 3 || rgb.size(0) != 3 || label.dim() != 2 || label.size(0) != rgb.size(1) ||
            label.size(1) != rgb.size(2))
            throw InputError("region labels: need rgb [3, H, W] and label [H, W]");
        const int rows = static_cast<int>(rgb.size(1)), cols = static_cast<int>(rgb.size(2));
        // [3, H, W] RGB float -> H x W BGR bytes for OpenCV.
        const at::Tensor bgr = (rgb.detach().to(at::kCPU).to(at::kFloat).flip({0}).permute({1, 2, 0}) * 255.0)
                                   .round()
                                   .clamp(0, 255)
                                   .to(at::kByte)
                                   .contiguous();
        const cv::Mat colour = cv::Mat(rows, cols, CV_8UC3, const_cast<void *>(bgr.data_ptr())).clone();
        const at::Tensor any = rgb.detach().to(at::kCPU).sum(0).gt(0).to(at::kByte).contiguous();
        const cv::Mat coloured = cv::Mat(rows, cols, CV_8UC1, const_cast<void *>(any.data_ptr())).clone();
        const cv::Mat regions = bevRegions(colour, coloured, options);

        const at::Tensor labels = label.detach().to(at::kCPU).to(at::kByte).contiguous();
        const std::uint8_t *in = labels.data_ptr<std::uint8_t>();
        double max_id = 0;
        cv::minMaxLoc(regions, nullptr, &max_id);
        std::vector<char> driven(static_cast<std::size_t>(max_id) + 1, 0);
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c)
            {
                const int id = regions.at<int>(r, c);
                if (id >= 0 && in[r * cols + c] == kLabelTraversable)
                    driven[static_cast<std::size_t>(id)] = 1;
            }
        at::Tensor out = at::full({rows, cols}, static_cast<int64_t>(kLabelUnlabelled), at::TensorOptions().dtype(at::kByte));
        std::uint8_t *dst = out.data_ptr<std::uint8_t>();
        for (int r = 0; r < rows; ++r)
            for (int c = 0; c < cols; ++c)
            {
                const int id = regions.at<int>(r, c);
                if (id >= 0)
                    dst[r * cols + c] = driven[static_cast<std::size_t>(id)] ? kLabelTraversable : kLabelNonTraversable;
            }
        return out;
    }
}  // namespace trav::learning
