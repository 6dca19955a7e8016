#include "trav/eval/PredictionImage.h"

#include "EvalFiles.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>

namespace trav::eval
{
    cv::Mat encodeTraversability(const cv::Mat &probability, const cv::Mat &observed)
    {
        if (probability.type() != CV_32FC1)
            throw InputError("traversability probability image: must be CV_32FC1");
        if (observed.type() != CV_8UC1)
            throw InputError("traversability observed mask: must be CV_8UC1");
        if (probability.size() != observed.size())
            throw InputError("traversability probability image (" + std::to_string(probability.cols) + " x " +
                             std::to_string(probability.rows) + ") and observed mask (" + std::to_string(observed.cols) +
                             " x " + std::to_string(observed.rows) + ") differ in size");
        cv::Mat codes(probability.size(), CV_8UC1);
        for (int row = 0; row < probability.rows; ++row)
        {
            const float *p = probability.ptr<float>(row);
            const std::uint8_t *seen = observed.ptr<std::uint8_t>(row);
            std::uint8_t *code = codes.ptr<std::uint8_t>(row);
            for (int col = 0; col < probability.cols; ++col)
            {
                if (seen[col] == 0)
                {
                    code[col] = kUnobservedCode;
                    continue;
                }
                if (!(p[col] >= 0.0F && p[col] <= 1.0F))
                    throw InputError("traversability probability " + std::to_string(p[col]) + " at row " +
                                     std::to_string(row) + ", column " + std::to_string(col) + " is not in [0, 1]");
                code[col] = static_cast<std::uint8_t>(std::lround(254.0 * static_cast<double>(p[col])));
            }
        }
        return codes;
    }

    TraversabilityImage decodeTraversability(const cv::Mat &codes)
    {
        if (codes.type() != CV_8UC1)
            throw InputError("prediction codes: must be CV_8UC1");
        TraversabilityImage image;
        image.probability = cv::Mat::zeros(codes.size(), CV_32FC1);
        image.observed = cv::Mat::zeros(codes.size(), CV_8UC1);
        for (int row = 0; row < codes.rows; ++row)
        {
            const std::uint8_t *code = codes.ptr<std::uint8_t>(row);
            float *p = image.probability.ptr<float>(row);
            std::uint8_t *seen = image.observed.ptr<std::uint8_t>(row);
            for (int col = 0; col < codes.cols; ++col)
                if (code[col] != kUnobservedCode)
                {
                    p[col] = static_cast<float>(code[col] / 254.0);
                    seen[col] = 255;
                }
        }
        return image;
    }

    void writeTraversabilityPng(const std::string &path, const cv::Mat &probability, const cv::Mat &observed)
    {
        const cv::Mat codes = encodeTraversability(probability, observed);
        io::writeFileAtomically(path, [&](const std::string &temp) { detail::writePng(temp, path, codes); });
    }

    cv::Mat readPredictionCodes(const std::string &path, int cells)
    {
        return detail::readGray8(path, "prediction '" + path + "'", cells);
    }

    TraversabilityImage readTraversabilityPng(const std::string &path, int cells)
    {
        return decodeTraversability(readPredictionCodes(path, cells));
    }

    cv::Mat readGroundTruthPng(const std::string &path, int cells)
    {
        const std::string what = "ground truth '" + path + "'";
        cv::Mat gt = detail::readGray8(path, what, cells);
        for (int row = 0; row < gt.rows; ++row)
        {
            const std::uint8_t *value = gt.ptr<std::uint8_t>(row);
            for (int col = 0; col < gt.cols; ++col)
                if (value[col] != kGtTraversable && value[col] != kGtNonTraversable && value[col] != kGtUnknown)
                    throw InputError(what + ": value " + std::to_string(value[col]) + " at row " + std::to_string(row) +
                                     ", column " + std::to_string(col) +
                                     " is not 0 (non-traversable), 128 (unknown) or 255 (traversable)");
        }
        return gt;
    }
}  // namespace trav::eval
