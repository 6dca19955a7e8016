#include "trav/eval/Reliability.h"

#include "trav/core/Error.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace trav::eval
{
    namespace
    {
        constexpr int kPlot = 420;   // pixels of the unit square
        constexpr int kLeft = 70;
        constexpr int kTop = 80;
        constexpr int kShareHeight = 80;  // the strip of sample shares under the plot
        const cv::Scalar kBlack(0, 0, 0);
        const cv::Scalar kGrey(170, 170, 170);
        const cv::Scalar kBar(180, 90, 20);    // blue (BGR)
        const cv::Scalar kGap(30, 30, 220);    // red: the miscalibration of each bin
        constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

        std::string fixed(double value, int digits)
        {
            if (!std::isfinite(value))
                return "undefined";
            char text[64];
            std::snprintf(text, sizeof text, "%.*f", digits, value);
            return text;
        }
    }  // namespace

    Reliability reliabilityOf(const ScoreHistogram &histogram, int bins)
    {
        if (bins < 1 || bins > 255)
            throw InputError("reliability: bins must lie in [1, 255], got " + std::to_string(bins));
        Reliability result;
        std::vector<double> score_sum(static_cast<std::size_t>(bins), 0.0);
        std::vector<std::uint64_t> traversable(static_cast<std::size_t>(bins), 0);
        result.bins.resize(static_cast<std::size_t>(bins));
        for (int b = 0; b < bins; ++b)
        {
            result.bins[static_cast<std::size_t>(b)].lower = static_cast<double>(b) / bins;
            result.bins[static_cast<std::size_t>(b)].upper = static_cast<double>(b + 1) / bins;
        }
        for (int code = 0; code <= 254; ++code)
        {
            const double score = code / 254.0;
            const auto b = static_cast<std::size_t>(std::min(bins - 1, static_cast<int>(std::floor(score * bins))));
            const std::uint64_t positives = histogram.positives(static_cast<std::uint8_t>(code));
            const std::uint64_t count = positives + histogram.negatives(static_cast<std::uint8_t>(code));
            result.bins[b].samples += count;
            score_sum[b] += score * static_cast<double>(count);
            traversable[b] += positives;
            result.samples += count;
        }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        double weighted_gap = 0.0;
        for (std::size_t b = 0; b < result.bins.size(); ++b)
        {
            ReliabilityBin &bin = result.bins[b];
            if (bin.samples == 0)
            {
                bin.mean_score = bin.traversable_fraction = nan;
                continue;
            }
            bin.mean_score = score_sum[b] / static_cast<double>(bin.samples);
            bin.traversable_fraction = static_cast<double>(traversable[b]) / static_cast<double>(bin.samples);
            const double gap = std::abs(bin.traversable_fraction - bin.mean_score);
            weighted_gap += gap * static_cast<double>(bin.samples);
            result.max_calibration_error = std::max(result.max_calibration_error, gap);
        }
        result.expected_calibration_error = result.samples > 0 ? weighted_gap / static_cast<double>(result.samples) : nan;
        if (result.samples == 0)
            result.max_calibration_error = nan;
        return result;
    }

    cv::Mat drawReliability(const Reliability &reliability, const std::string &title)
    {
        const int width = kLeft + kPlot + 40;
        const int height = kTop + kPlot + kShareHeight + 70;
        cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
        const auto x_of = [&](double v) { return kLeft + static_cast<int>(std::lround(v * kPlot)); };
        const auto y_of = [&](double v) { return kTop + static_cast<int>(std::lround((1.0 - v) * kPlot)); };
        cv::putText(image, title, {10, 28}, kFont, 0.6, kBlack, 1, cv::LINE_AA);
        cv::putText(image,
                    "ECE " + fixed(reliability.expected_calibration_error, 3) + "   MCE " +
                        fixed(reliability.max_calibration_error, 3) + "   " + std::to_string(reliability.samples) + " cells",
                    {10, 56}, kFont, 0.5, kBlack, 1, cv::LINE_AA);
        std::uint64_t largest = 1;
        for (const ReliabilityBin &bin : reliability.bins)
            largest = std::max(largest, bin.samples);
        const int share_top = kTop + kPlot + 30;
        for (const ReliabilityBin &bin : reliability.bins)
        {
            const int x0 = x_of(bin.lower) + 1, x1 = x_of(bin.upper) - 1;
            if (bin.samples > 0)
            {
                cv::rectangle(image, {x0, y_of(bin.traversable_fraction)}, {x1, y_of(0.0)}, kBar, cv::FILLED);
                cv::line(image, {x0, y_of(bin.mean_score)}, {x1, y_of(bin.mean_score)}, kGap, 2);
            }
            const int bar = static_cast<int>(std::lround(static_cast<double>(bin.samples) / static_cast<double>(largest) *
                                                         (kShareHeight - 10)));
            cv::rectangle(image, {x0, share_top + kShareHeight - bar}, {x1, share_top + kShareHeight}, kGrey, cv::FILLED);
        }
        cv::rectangle(image, {x_of(0.0), y_of(1.0)}, {x_of(1.0), y_of(0.0)}, kBlack, 1);
        cv::line(image, {x_of(0.0), y_of(0.0)}, {x_of(1.0), y_of(1.0)}, kGrey, 1, cv::LINE_AA);
        for (int tick = 0; tick <= 10; tick += 2)
        {
            const double v = tick / 10.0;
            cv::putText(image, fixed(v, 1), {x_of(v) - 12, y_of(0.0) + 18}, kFont, 0.4, kBlack, 1, cv::LINE_AA);
            cv::putText(image, fixed(v, 1), {kLeft - 32, y_of(v) + 4}, kFont, 0.4, kBlack, 1, cv::LINE_AA);
        }
        cv::putText(image, "score T (bars: truly traversable fraction; red: mean T)", {kLeft - 20, share_top - 2}, kFont,
                    0.4, kBlack, 1, cv::LINE_AA);
        cv::putText(image, "cells per bin", {kLeft, height - 12}, kFont, 0.4, kBlack, 1, cv::LINE_AA);
        return image;
    }
}  // namespace trav::eval
