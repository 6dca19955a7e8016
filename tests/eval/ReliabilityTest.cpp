// The reliability diagram and calibration errors against hand-computed values.
#include "trav/core/Error.h"
#include "trav/eval/Reliability.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trav::eval
{
    TEST(Reliability, BinsScoresAndComputesTheCalibrationErrors)
    {
        ScoreHistogram histogram;
        // Code 0 (T = 0): 3 non-traversable, 1 traversable. Code 254 (T = 1): 4 traversable.
        // Code 127 (T = 0.5): 1 traversable, 1 not.
        for (int i = 0; i < 3; ++i)
            histogram.add(0, false);
        histogram.add(0, true);
        for (int i = 0; i < 4; ++i)
            histogram.add(254, true);
        histogram.add(127, true);
        histogram.add(127, false);
        const Reliability r = reliabilityOf(histogram, 2);
        ASSERT_EQ(r.bins.size(), 2u);
        EXPECT_EQ(r.samples, 10u);
        // Bin [0, 0.5): the four cells at T = 0, one traversable.
        EXPECT_EQ(r.bins[0].samples, 4u);
        EXPECT_DOUBLE_EQ(r.bins[0].mean_score, 0.0);
        EXPECT_DOUBLE_EQ(r.bins[0].traversable_fraction, 0.25);
        // Bin [0.5, 1]: 127 / 254 = 0.5 falls here with the four at 1: mean (2 x 0.5 + 4) / 6, 5 of 6 traversable.
        EXPECT_EQ(r.bins[1].samples, 6u);
        EXPECT_NEAR(r.bins[1].mean_score, 5.0 / 6.0, 1e-12);
        EXPECT_NEAR(r.bins[1].traversable_fraction, 5.0 / 6.0, 1e-12);
        EXPECT_NEAR(r.expected_calibration_error, 0.4 * 0.25, 1e-12);
        EXPECT_NEAR(r.max_calibration_error, 0.25, 1e-12);
        const cv::Mat picture = drawReliability(r, "test");
        EXPECT_EQ(picture.type(), CV_8UC3);
        EXPECT_GT(picture.cols, 400);
    }

    TEST(Reliability, EmptyHistogramsAndBadBinCounts)
    {
        const Reliability r = reliabilityOf(ScoreHistogram(), 10);
        EXPECT_EQ(r.samples, 0u);
        EXPECT_TRUE(std::isnan(r.expected_calibration_error));
        EXPECT_TRUE(std::isnan(r.bins[3].mean_score));
        EXPECT_NO_THROW(drawReliability(r, "empty"));
        EXPECT_THROW(reliabilityOf(ScoreHistogram(), 0), InputError);
        EXPECT_THROW(reliabilityOf(ScoreHistogram(), 256), InputError);
    }
}  // namespace trav::eval
