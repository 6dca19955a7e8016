// Tests of HybridAStar's private curve-length table (planners/src/CurveLengthTable.h).
#include "CurveLengthTable.h"

#include "trav/curves/PlanarCurve.h"
#include "trav/curves/RobustDubinsStateSpace.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace trav::planners::test
{
    namespace
    {
        namespace ob = ompl::base;
        constexpr double kRadius = 2.5;
        constexpr double kCell = 0.2;
        constexpr int kBins = 72;

        struct Curve
        {
            const char *name;
            curves::PlanarCurveModel model;
        };

        std::vector<Curve> curves()
        {
            return {{"reeds-shepp", curves::PlanarCurveModel(std::make_shared<ob::ReedsSheppStateSpace>(kRadius))},
                    {"dubins", curves::PlanarCurveModel(std::make_shared<curves::RobustDubinsStateSpace>(kRadius))}};
        }

        /// The exact curve length from pose a to pose b.
        double exact(const curves::PlanarCurveModel &model, const curves::Pose2D &a, const curves::Pose2D &b)
        {
            ob::ScopedState<> sa(model.space());
            ob::ScopedState<> sb(model.space());
            curves::setPose(sa.get(), a);
            curves::setPose(sb.get(), b);
            return model.length(sa.get(), sb.get());
        }

        detail::TrigPose trig(const curves::Pose2D &p)
        {
            return {p.x, p.y, p.yaw, std::cos(p.yaw), std::sin(p.yaw)};
        }

        /// The pose at lattice point (iu, iv, k) of the goal's frame, in the world.
        curves::Pose2D latticePose(const curves::Pose2D &goal, int iu, int iv, int k)
        {
            const double u = iu * kCell;
            const double v = iv * kCell;
            return {goal.x + std::cos(goal.yaw) * u - std::sin(goal.yaw) * v,
                    goal.y + std::sin(goal.yaw) * u + std::cos(goal.yaw) * v,
                    curves::wrapAngle(goal.yaw + k * 2.0 * M_PI / kBins)};
        }
    }  // namespace

    TEST(CurveLengthTable, IsExactAtLatticePointsOnBothSidesOfTheGoal)
    {
        // The stored half (v >= 0) serves v < 0 by mirror symmetry: both sides must match the solver.
        std::mt19937 rng(3);
        std::uniform_int_distribution<int> offset(-60, 60);
        std::uniform_int_distribution<int> bin(0, kBins - 1);
        std::uniform_real_distribution<double> pos(-20.0, 20.0);
        std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
        for (const Curve &c : curves())
        {
            detail::CurveLengthTable table;
            ASSERT_TRUE(table.configure(c.model, kCell, kBins)) << c.name;
            for (int i = 0; i < 300; ++i)
            {
                const curves::Pose2D goal{pos(rng), pos(rng), yaw(rng)};
                const curves::Pose2D pose = latticePose(goal, offset(rng), offset(rng), bin(rng));
                EXPECT_NEAR(table.length(pose, trig(goal)), exact(c.model, pose, goal), 1e-4) << c.name << " " << i;
            }
            // The goal's own lattice point has length 0 (stored as a marker, read back as 0).
            const curves::Pose2D goal{1.0, 2.0, 0.5};
            EXPECT_EQ(table.length(goal, trig(goal)), 0.0) << c.name;
            EXPECT_EQ(table.length(goal, trig(goal)), 0.0) << c.name;
        }
    }

    TEST(CurveLengthTable, OffLatticeErrorIsBoundedByTheCurveToTheLatticePoint)
    {
        // The table answers with the length from the nearest lattice point q: by the triangle inequality of
        // shortest curves, |L(p, g) - L(q, g)| <= max(L(p, q), L(q, p)).
        std::mt19937 rng(4);
        std::uniform_real_distribution<double> rel(-12.0, 12.0);
        std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
        for (const Curve &c : curves())
        {
            detail::CurveLengthTable table;
            ASSERT_TRUE(table.configure(c.model, kCell, kBins));
            const curves::Pose2D goal{3.0, -1.0, 2.0};
            double worst_relative = 0.0;
            for (int i = 0; i < 500; ++i)
            {
                const double u = rel(rng);
                const double v = rel(rng);
                const double theta = yaw(rng);
                const curves::Pose2D pose{goal.x + std::cos(goal.yaw) * u - std::sin(goal.yaw) * v,
                                          goal.y + std::sin(goal.yaw) * u + std::cos(goal.yaw) * v,
                                          curves::wrapAngle(goal.yaw + theta)};
                const double k = std::round(theta / (2.0 * M_PI / kBins));
                const curves::Pose2D q = latticePose(goal, static_cast<int>(std::lround(u / kCell)),
                                                     static_cast<int>(std::lround(v / kCell)), static_cast<int>(k));
                const double truth = exact(c.model, pose, goal);
                const double got = table.length(pose, trig(goal));
                const double bound = std::max(exact(c.model, pose, q), exact(c.model, q, pose));
                EXPECT_LE(std::abs(got - truth), bound + 1e-4) << c.name << " sample " << i;
                if (truth > 4.0 * kRadius)
                    worst_relative = std::max(worst_relative, std::abs(got - truth) / truth);
            }
            // Reeds-Shepp lengths are continuous: far from the goal the rounding is a few percent at most.
            if (std::string(c.name) == "reeds-shepp")
                EXPECT_LT(worst_relative, 0.05);
        }
    }

    TEST(CurveLengthTable, ServesThousandsOfEntriesAcrossItsGrowth)
    {
        // More entries than the first slots hold: every one must survive the rehashing.
        const Curve c = curves().front();
        detail::CurveLengthTable table;
        ASSERT_TRUE(table.configure(c.model, kCell, kBins));
        const curves::Pose2D goal{0.0, 0.0, 0.0};
        std::vector<std::pair<curves::Pose2D, double>> asked;
        for (int iu = -20; iu < 20; ++iu)
            for (int iv = 0; iv < 20; ++iv)
                for (int k = 0; k < kBins; k += 12)
                {
                    const curves::Pose2D pose = latticePose(goal, iu, iv, k);
                    asked.emplace_back(pose, table.length(pose, trig(goal)));
                }
        EXPECT_EQ(table.solvedCount(), asked.size());
        for (const auto &[pose, first] : asked)
        {
            ASSERT_EQ(table.length(pose, trig(goal)), first);
            ASSERT_NEAR(first, exact(c.model, pose, goal), 1e-4);
        }
        EXPECT_EQ(table.solvedCount(), asked.size());
    }

    TEST(CurveLengthTable, PosesBeyondItsKeysAreSolvedExactly)
    {
        // Keys hold 2^20 cells each way: with 0.1 mm cells that is 104 m, so a pose 150 m away is solved
        // exactly, unrounded, and not stored.
        const Curve c = curves().front();
        detail::CurveLengthTable table;
        ASSERT_TRUE(table.configure(c.model, 1e-4, kBins));
        const curves::Pose2D goal{0.0, 0.0, 0.3};
        const curves::Pose2D far{150.03, -6.17, 1.234};
        EXPECT_DOUBLE_EQ(table.length(far, trig(goal)), exact(c.model, far, goal));
        EXPECT_EQ(table.solvedCount(), 0U);
        EXPECT_EQ(table.askedCount(), 1U);
    }

    TEST(CurveLengthTable, KeepsItsEntriesForEveryGoalUntilTheCurveOrLatticeChanges)
    {
        const Curve c = curves().front();
        detail::CurveLengthTable table;
        ASSERT_TRUE(table.configure(c.model, kCell, kBins));
        const curves::Pose2D goal_a{0.0, 0.0, 0.0};
        const curves::Pose2D goal_b{7.0, -3.0, 1.0};
        // The same relative pose from two goals is one entry.
        const curves::Pose2D pose_a = latticePose(goal_a, 12, -7, 30);
        const curves::Pose2D pose_b = latticePose(goal_b, 12, -7, 30);
        const double la = table.length(pose_a, trig(goal_a));
        EXPECT_EQ(table.solvedCount(), 1U);
        EXPECT_NEAR(table.length(pose_b, trig(goal_b)), la, 1e-6);
        EXPECT_EQ(table.solvedCount(), 1U);
        EXPECT_EQ(table.askedCount(), 2U);
        // Its mirror image too.
        table.length(latticePose(goal_a, 12, 7, kBins - 30), trig(goal_a));
        EXPECT_EQ(table.solvedCount(), 1U);

        ASSERT_TRUE(table.configure(c.model, kCell, kBins));  // unchanged: kept
        EXPECT_EQ(table.solvedCount(), 1U);
        ASSERT_TRUE(table.configure(c.model, kCell, 36));  // other bins: rebuilt
        EXPECT_EQ(table.solvedCount(), 0U);
        const curves::PlanarCurveModel wider(std::make_shared<ob::ReedsSheppStateSpace>(2.0 * kRadius));
        table.length(pose_a, trig(goal_a));
        ASSERT_TRUE(table.configure(wider, kCell, 36));  // other radius: rebuilt
        EXPECT_EQ(table.solvedCount(), 0U);
        EXPECT_NEAR(table.length(pose_a, trig(goal_a)), exact(wider, pose_a, goal_a), 1e-4);
    }

    TEST(CurveLengthTable, RefusesStraightCurvesAndBadSizes)
    {
        detail::CurveLengthTable table;
        const curves::PlanarCurveModel straight(std::make_shared<ob::SE2StateSpace>());
        EXPECT_FALSE(table.configure(straight, kCell, kBins));
        EXPECT_FALSE(table.enabled());
        const Curve c = curves().front();
        EXPECT_FALSE(table.configure(c.model, 0.0, kBins));
        EXPECT_FALSE(table.configure(c.model, kCell, 0));
        EXPECT_FALSE(table.configure(c.model, std::nan(""), kBins));
        EXPECT_TRUE(table.configure(c.model, kCell, kBins));
        EXPECT_TRUE(table.enabled());
    }
}  // namespace trav::planners::test
