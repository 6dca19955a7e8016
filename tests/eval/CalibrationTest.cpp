// The isotonic calibration: pool-adjacent-violators against a hand-computed fit, its application to a
// histogram, calibration.json round trip and its errors.
#include "trav/core/Error.h"
#include "trav/eval/Calibration.h"

#include "TempDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace trav::eval
{
    namespace
    {
        ScoreHistogram violatingHistogram()
        {
            ScoreHistogram h;
            h.add(0, true, 1);  // code 0: 1 of 4 traversable
            h.add(0, false, 3);
            h.add(100, true, 3);  // code 100: 3 of 4
            h.add(100, false, 1);
            h.add(200, true, 1);  // code 200: 1 of 2, below code 100's 0.75: pooled with it
            h.add(200, false, 1);
            return h;
        }
    }  // namespace

    TEST(IsotonicCalibration, PoolsAdjacentViolatorsIntoAMonotoneMap)
    {
        const IsotonicCalibration c = fitIsotonicCalibration(violatingHistogram());
        EXPECT_EQ(c.positives, 5u);
        EXPECT_EQ(c.negatives, 5u);
        EXPECT_FLOAT_EQ(c.probability[0], 0.25F);
        for (int code : {1, 99, 100, 150, 200, 201, 254})  // codes 1..200: the pooled block (4 of 6); above: its value
            EXPECT_FLOAT_EQ(c.probability[static_cast<std::size_t>(code)], 4.0F / 6.0F) << code;
        for (std::size_t code = 1; code < 255; ++code)
            EXPECT_GE(c.probability[code], c.probability[code - 1]);
        EXPECT_FLOAT_EQ(c(0.0F), 0.25F);
        EXPECT_FLOAT_EQ(c(1.0F), 4.0F / 6.0F);
        EXPECT_FLOAT_EQ(c(7.0F), 4.0F / 6.0F);  // clamped
        EXPECT_TRUE(std::isnan(c(std::nanf(""))));

        const ScoreHistogram moved = applyCalibration(c, violatingHistogram());
        EXPECT_EQ(moved.positives(64), 1u);  // round(254 x 0.25) = 64 (63.5 rounds up)
        EXPECT_EQ(moved.negatives(64), 3u);
        EXPECT_EQ(moved.positives(169), 4u);  // round(254 x 4 / 6) = 169
        EXPECT_EQ(moved.negatives(169), 2u);
        EXPECT_EQ(moved.total(), 10u);
    }

    TEST(IsotonicCalibration, NeedsBothClasses)
    {
        ScoreHistogram only_traversable;
        only_traversable.add(10, true, 5);
        EXPECT_THROW(fitIsotonicCalibration(only_traversable), InputError);
        EXPECT_THROW(fitIsotonicCalibration(ScoreHistogram()), InputError);
    }

    TEST(IsotonicCalibration, FilesRoundTripAndBadFilesAreNamed)
    {
        const test::TempDir dir;
        const IsotonicCalibration c = fitIsotonicCalibration(violatingHistogram());
        std::ofstream(dir.file("calibration.json")) << calibrationJson(c, "self-supervised labels of a test");
        const IsotonicCalibration back = loadCalibration(dir.file("calibration.json"));
        EXPECT_EQ(back.probability, c.probability);
        EXPECT_EQ(back.positives, 5u);

        std::ofstream(dir.file("format.json")) << R"({"format": "other", "probability": []})";
        std::ofstream(dir.file("short.json")) << R"({"format": "trav-calibration/1", "probability": [0.5]})";
        std::string decreasing = R"({"format": "trav-calibration/1", "probability": [0.9)";
        for (int i = 1; i < 255; ++i)
            decreasing += ", 0.1";
        std::ofstream(dir.file("decreasing.json")) << decreasing << "]}";
        std::ofstream(dir.file("broken.json")) << "{";
        std::string counts = R"({"format": "trav-calibration/1", "positives": 1e30, "probability": [0.5)";
        for (int i = 1; i < 255; ++i)
            counts += ", 0.5";
        std::ofstream(dir.file("counts.json")) << counts << "]}";
        const std::pair<const char *, const char *> cases[] = {{"format.json", "format"},
                                                               {"short.json", "255"},
                                                               {"decreasing.json", "probability[1]"},
                                                               {"broken.json", "not JSON"},
                                                               {"counts.json", "positives"},
                                                               {"missing.json", "does not exist"}};
        for (const auto &[name, expected] : cases)
        {
            try
            {
                loadCalibration(dir.file(name));
                ADD_FAILURE() << name << " loaded";
            }
            catch (const InputError &e)
            {
                EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
                EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
            }
        }
    }
}  // namespace trav::eval
