#include "trav/core/Error.h"
#include "trav/plugin/CostFunction.h"
#include "trav/plugin/PlanningOptions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trav::plugin
{
    TEST(CostFunction, LinearAndNegativeLogValues)
    {
        CostFunctionOptions linear;
        linear.weight = 4.0;
        EXPECT_DOUBLE_EQ(stateCostOf(1.0, linear), 1.0);
        EXPECT_DOUBLE_EQ(stateCostOf(0.0, linear), 5.0);
        EXPECT_DOUBLE_EQ(stateCostOf(0.75, linear), 2.0);
        CostFunctionOptions neglog;
        neglog.model = CostModel::NegativeLog;
        neglog.weight = 2.0;
        neglog.min_probability = 0.01;
        EXPECT_DOUBLE_EQ(stateCostOf(1.0, neglog), 1.0);
        EXPECT_NEAR(stateCostOf(0.5, neglog), 1.0 + 2.0 * std::log(2.0), 1e-12);
        EXPECT_NEAR(stateCostOf(0.0, neglog), 1.0 - 2.0 * std::log(0.01), 1e-12);  // floored
    }

    TEST(CostFunction, IsNonIncreasingInProbabilityAndAtLeastOne)
    {
        for (const CostModel model : {CostModel::Linear, CostModel::NegativeLog})
        {
            CostFunctionOptions options;
            options.model = model;
            double previous = stateCostOf(0.0, options);
            for (int i = 1; i <= 1000; ++i)
            {
                const double cost = stateCostOf(i / 1000.0, options);
                ASSERT_LE(cost, previous) << toString(model) << " at p = " << i / 1000.0;
                ASSERT_GE(cost, 1.0);
                previous = cost;
            }
        }
    }

    TEST(CostFunction, OptionsSayWhatIsWrong)
    {
        CostFunctionOptions options;
        options.weight = -1.0;
        EXPECT_NE(options.validate().find("weight"), std::string::npos);
        options = {};
        options.min_probability = 0.0;
        EXPECT_NE(options.validate().find("min_probability"), std::string::npos);
        EXPECT_THROW(parseCostModel("quadratic"), InputError);
        EXPECT_EQ(parseCostModel("neglog"), CostModel::NegativeLog);

        PlanningOptions planning;
        EXPECT_TRUE(planning.validate().empty()) << planning.validate();
        planning.turning_radius = 0.0;
        EXPECT_NE(planning.validate().find("turning_radius"), std::string::npos);
        planning = {};
        planning.footprint.rear_overhang = 10.0;
        EXPECT_NE(planning.validate().find("rear_overhang"), std::string::npos);
        planning = {};
        planning.lethal_probability = std::nan("");
        EXPECT_NE(planning.validate().find("lethal_probability"), std::string::npos);
        EXPECT_THROW(parseSpaceType("se3"), InputError);
        EXPECT_THROW(parseUnknownPolicy("maybe"), InputError);
    }
}  // namespace trav::plugin
