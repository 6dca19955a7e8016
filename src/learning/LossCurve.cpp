#include "LossCurve.h"

#include "AtomicWrite.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace trav::learning
{
    namespace
    {
        constexpr int kWidth = 900;
        constexpr int kHeight = 500;
        constexpr int kMargin = 60;
        constexpr int kEpochPanelHeight = 220;  // the per-epoch panel below the loss curves

        /// Moving average over `window` steps (the raw per-step losses are noisy).
        std::vector<double> smoothed(const std::vector<double> &values, std::size_t window)
        {
            std::vector<double> out(values.size(), std::numeric_limits<double>::quiet_NaN());
            double sum = 0;
            std::size_t count = 0;
            for (std::size_t i = 0; i < values.size(); ++i)
            {
                if (std::isfinite(values[i]))
                {
                    sum += values[i];
                    ++count;
                }
                if (i >= window && std::isfinite(values[i - window]))
                {
                    sum -= values[i - window];
                    --count;
                }
                if (count > 0)
                    out[i] = sum / static_cast<double>(count);
            }
            return out;
        }
    }  // namespace

    void writeLossCurve(const std::string &path, const std::vector<LossSeries> &series, const LossSeries &per_epoch)
    {
        cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
        std::size_t steps = 1;
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        std::vector<std::vector<double>> curves;
        for (const auto &s : series)
        {
            steps = std::max(steps, s.values.size());
            curves.push_back(smoothed(s.values, std::max<std::size_t>(1, s.values.size() / 50)));
            for (double v : curves.back())
                if (std::isfinite(v))
                {
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
        }
        if (!std::isfinite(lo))
        {
            lo = 0;
            hi = 1;
        }
        if (hi - lo < 1e-9)
            hi = lo + 1;
        cv::rectangle(image, cv::Point(kMargin, kMargin), cv::Point(kWidth - kMargin, kHeight - kMargin), cv::Scalar(0, 0, 0));
        const auto toPixel = [&](std::size_t i, double v) {
            const double x = kMargin + (kWidth - 2.0 * kMargin) * static_cast<double>(i) / static_cast<double>(std::max<std::size_t>(1, steps - 1));
            const double y = kHeight - kMargin - (kHeight - 2.0 * kMargin) * (v - lo) / (hi - lo);
            return cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
        };
        const cv::Scalar colours[] = {{200, 0, 0}, {0, 150, 0}, {0, 0, 220}, {0, 0, 0}, {150, 0, 150}};
        for (std::size_t c = 0; c < curves.size(); ++c)
        {
            std::vector<cv::Point> points;
            for (std::size_t i = 0; i < curves[c].size(); ++i)
                if (std::isfinite(curves[c][i]))
                    points.push_back(toPixel(i, curves[c][i]));
            const cv::Scalar colour = colours[c % 5];
            if (points.size() >= 2)
                cv::polylines(image, points, false, colour, 2, cv::LINE_AA);
            cv::putText(image, series[c].name, cv::Point(kMargin + 10 + 170 * static_cast<int>(c), kMargin - 15),
                        cv::FONT_HERSHEY_SIMPLEX, 0.55, colour, 1, cv::LINE_AA);
        }
        char text[64];
        std::snprintf(text, sizeof text, "%.3g", hi);
        cv::putText(image, text, cv::Point(5, kMargin + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
        std::snprintf(text, sizeof text, "%.3g", lo);
        cv::putText(image, text, cv::Point(5, kHeight - kMargin), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
        std::snprintf(text, sizeof text, "step (%zu)", steps);
        cv::putText(image, text, cv::Point(kWidth / 2 - 40, kHeight - 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
        if (!per_epoch.values.empty())
        {
            cv::Mat panel(kEpochPanelHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
            const int top = 30, bottom = kEpochPanelHeight - 40;
            cv::rectangle(panel, cv::Point(kMargin, top), cv::Point(kWidth - kMargin, bottom), cv::Scalar(0, 0, 0));
            const std::size_t epochs = per_epoch.values.size();
            const auto toPanel = [&](std::size_t i, double v) {
                const double x = kMargin + (kWidth - 2.0 * kMargin) * (epochs > 1 ? static_cast<double>(i) / static_cast<double>(epochs - 1) : 0.5);
                const double y = bottom - (bottom - top) * std::clamp(v, 0.0, 1.0);
                return cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
            };
            const cv::Scalar colour(0, 120, 220);
            std::vector<cv::Point> points;
            for (std::size_t i = 0; i < epochs; ++i)
                if (std::isfinite(per_epoch.values[i]))
                {
                    points.push_back(toPanel(i, per_epoch.values[i]));
                    cv::circle(panel, points.back(), 3, colour, cv::FILLED, cv::LINE_AA);
                }
            if (points.size() >= 2)
                cv::polylines(panel, points, false, colour, 2, cv::LINE_AA);
            cv::putText(panel, per_epoch.name, cv::Point(kMargin + 10, top - 10), cv::FONT_HERSHEY_SIMPLEX, 0.55, colour, 1, cv::LINE_AA);
            cv::putText(panel, "1", cv::Point(kMargin - 20, top + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
            cv::putText(panel, "0", cv::Point(kMargin - 20, bottom), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
            std::snprintf(text, sizeof text, "epoch (%zu)", epochs);
            cv::putText(panel, text, cv::Point(kWidth / 2 - 40, kEpochPanelHeight - 12), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
            cv::vconcat(image, panel, image);
        }
        writeAtomically(path, [&](const std::string &temp) {
            if (!cv::imwrite(temp, image))
                throw InputError(path + ": cannot write the loss curve");
        });
    }
}  // namespace trav::learning
