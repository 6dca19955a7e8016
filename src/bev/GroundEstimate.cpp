#include "GroundEstimate.h"

#include <opencv2/imgproc.hpp>

namespace trav::bev::detail
{
    namespace
    {
        /// The sum of `values` over a window x window square around every cell (zero outside the grid).
        cv::Mat windowSum(const cv::Mat &values, int window)
        {
            cv::Mat sum;
            cv::boxFilter(values, sum, CV_32F, cv::Size(window, window), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
            return sum;
        }
    }  // namespace

    cv::Mat estimateGround(const cv::Mat &floor, int window, float band)
    {
        cv::Mat lowest;
        cv::erode(floor, lowest, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(window, window)));
        cv::Mat candidate(floor.size(), CV_32F);
        cv::Mat candidate_floor(floor.size(), CV_32F);
        for (int r = 0; r < floor.rows; ++r)
        {
            const float *f = floor.ptr<float>(r);
            const float *low = lowest.ptr<float>(r);
            float *c = candidate.ptr<float>(r);
            float *cf = candidate_floor.ptr<float>(r);
            for (int col = 0; col < floor.cols; ++col)
            {
                const bool is_ground = f[col] < kNoFloor && f[col] <= low[col] + band;
                c[col] = is_ground ? 1.0f : 0.0f;
                cf[col] = is_ground ? f[col] : 0.0f;
            }
        }
        const cv::Mat count = windowSum(candidate, window);
        const cv::Mat sum = windowSum(candidate_floor, window);
        cv::Mat ground = lowest.clone();
        for (int r = 0; r < floor.rows; ++r)
        {
            const float *n = count.ptr<float>(r);
            const float *s = sum.ptr<float>(r);
            float *g = ground.ptr<float>(r);
            for (int col = 0; col < floor.cols; ++col)
                if (n[col] > 0.5f)
                    g[col] = s[col] / n[col];
        }
        return ground;
    }
}  // namespace trav::bev::detail
