#include "CurvePlot.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

namespace trav::eval::detail
{
    namespace
    {
        constexpr int kPlotSize = 420;  // pixels of the unit square
        constexpr int kLeft = 70;
        constexpr int kTop = 40;
        constexpr int kPanelWidth = kLeft + kPlotSize + 30;
        constexpr int kPanelHeight = kTop + kPlotSize + 60;
        constexpr int kTitleHeight = 40;
        const cv::Scalar kBlack(0, 0, 0);
        const cv::Scalar kGrey(170, 170, 170);
        const cv::Scalar kLightGrey(230, 230, 230);
        const cv::Scalar kCurve(180, 90, 20);   // blue (BGR)
        const cv::Scalar kMarker(30, 30, 220);  // red
        constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

        std::string fixed(double value, int digits = 4)
        {
            if (!std::isfinite(value))
                return "undefined";
            char text[64];
            std::snprintf(text, sizeof text, "%.*f", digits, value);
            return text;
        }

        /// One panel: the unit square at (origin_x, kTitleHeight + kTop).
        class Panel
        {
        public:
            Panel(cv::Mat &image, int origin_x) : image_(image), x0_(origin_x + kLeft), y0_(kTitleHeight + kTop)
            {
            }

            cv::Point at(double u, double v) const
            {
                return {x0_ + static_cast<int>(std::lround(u * kPlotSize)),
                        y0_ + static_cast<int>(std::lround((1.0 - v) * kPlotSize))};
            }

            void axes(const std::string &x_label, const std::string &y_label, const std::string &heading)
            {
                for (int i = 0; i <= 5; ++i)
                {
                    const double t = i / 5.0;
                    cv::line(image_, at(t, 0), at(t, 1), kLightGrey, 1);
                    cv::line(image_, at(0, t), at(1, t), kLightGrey, 1);
                    const std::string label = fixed(t, 1);
                    cv::putText(image_, label, at(t, 0) + cv::Point(-10, 20), kFont, 0.4, kBlack, 1, cv::LINE_AA);
                    cv::putText(image_, label, at(0, t) + cv::Point(-30, 4), kFont, 0.4, kBlack, 1, cv::LINE_AA);
                }
                cv::rectangle(image_, at(0, 1), at(1, 0), kBlack, 1);
                cv::putText(image_, x_label, at(0.5, 0) + cv::Point(-30, 45), kFont, 0.55, kBlack, 1, cv::LINE_AA);
                cv::putText(image_, y_label, at(0, 1) + cv::Point(-60, -12), kFont, 0.55, kBlack, 1, cv::LINE_AA);
                cv::putText(image_, heading, at(0.35, 1) + cv::Point(0, -12), kFont, 0.6, kBlack, 1, cv::LINE_AA);
            }

            void line(double u0, double v0, double u1, double v1, const cv::Scalar &colour)
            {
                cv::line(image_, at(u0, v0), at(u1, v1), colour, 1, cv::LINE_AA);
            }

            /// A polyline through (u, v) points, consecutive equal pixels merged.
            void curve(const std::vector<cv::Point2d> &points)
            {
                std::vector<cv::Point> pixels;
                for (const cv::Point2d &point : points)
                {
                    if (!std::isfinite(point.x) || !std::isfinite(point.y))
                        continue;
                    const cv::Point pixel = at(point.x, point.y);
                    if (pixels.empty() || pixels.back() != pixel)
                        pixels.push_back(pixel);
                }
                if (pixels.size() >= 2)
                    cv::polylines(image_, pixels, false, kCurve, 2, cv::LINE_AA);
            }

            void marker(double u, double v)
            {
                if (std::isfinite(u) && std::isfinite(v))
                    cv::circle(image_, at(u, v), 5, kMarker, 2, cv::LINE_AA);
            }

            /// Legend lines in the lower right corner of the square.
            void legend(const std::vector<std::pair<std::string, cv::Scalar>> &entries)
            {
                const int line_height = 20;
                cv::Point corner = at(0.45, 0) + cv::Point(0, -10 - line_height * static_cast<int>(entries.size()));
                cv::rectangle(image_, corner + cv::Point(-6, -4),
                              at(1, 0) + cv::Point(-4, -6), cv::Scalar(255, 255, 255), cv::FILLED);
                for (const auto &[text, colour] : entries)
                {
                    corner.y += line_height;
                    cv::line(image_, corner + cv::Point(0, -5), corner + cv::Point(18, -5), colour, 2);
                    cv::putText(image_, text, corner + cv::Point(24, 0), kFont, 0.45, kBlack, 1, cv::LINE_AA);
                }
            }

        private:
            cv::Mat &image_;
            int x0_;
            int y0_;
        };
    }  // namespace

    cv::Mat drawCurvePanels(const BinaryMetrics &metrics, const std::string &title)
    {
        cv::Mat image(kTitleHeight + kPanelHeight, 2 * kPanelWidth, CV_8UC3, cv::Scalar(255, 255, 255));
        cv::putText(image, title, cv::Point(kLeft, 28), kFont, 0.65, kBlack, 1, cv::LINE_AA);
        const OperatingPoint &best = metrics.best_f1;
        const std::string tau = "tau* " + fixed(best.threshold, 3) + " (F1 " + fixed(best.f1, 3) + ")";

        Panel roc(image, 0);
        roc.axes("FPR", "TPR (recall)", "ROC");
        roc.line(0, 0, 1, 1, kGrey);
        std::vector<cv::Point2d> roc_points;
        for (const RocPoint &point : metrics.roc)
            roc_points.emplace_back(point.fpr, point.tpr);
        roc.curve(roc_points);
        roc.marker(best.fpr, best.recall);
        roc.legend({{"AUROC " + fixed(metrics.auroc), kCurve}, {"chance", kGrey}, {tau, kMarker}});

        Panel pr(image, kPanelWidth);
        pr.axes("recall", "precision", "precision-recall");
        const std::uint64_t total = metrics.positives + metrics.negatives;
        const double positive_rate =
            total == 0 ? std::nan("") : static_cast<double>(metrics.positives) / static_cast<double>(total);
        if (std::isfinite(positive_rate))
            pr.line(0, positive_rate, 1, positive_rate, kGrey);
        // Step-wise, as AP integrates it: precision P_j over (R_{j-1}, R_j].
        std::vector<cv::Point2d> pr_points;
        for (std::size_t j = 1; j < metrics.pr.size(); ++j)
        {
            pr_points.emplace_back(metrics.pr[j - 1].recall, metrics.pr[j].precision);
            pr_points.emplace_back(metrics.pr[j].recall, metrics.pr[j].precision);
        }
        pr.curve(pr_points);
        pr.marker(best.recall, best.precision);
        pr.legend({{"AP " + fixed(metrics.average_precision), kCurve},
                   {"chance (positive rate " + fixed(positive_rate, 3) + ")", kGrey},
                   {tau, kMarker}});
        return image;
    }
}  // namespace trav::eval::detail
