// The curve model and the robust Dubins space.
#include "trav/curves/PlanarCurve.h"
#include "trav/curves/RobustDubinsStateSpace.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace trav::curves
{
    namespace ob = ompl::base;

    namespace
    {
        ob::ScopedState<ob::SE2StateSpace> state(const ob::StateSpacePtr &space, double x, double y, double yaw)
        {
            ob::ScopedState<ob::SE2StateSpace> s(space);
            s->setXY(x, y);
            s->setYaw(yaw);
            return s;
        }
    }  // namespace

    TEST(RobustDubins, HandlesTheStatesThatAbortOmplsDubinsSpace)
    {
        auto space = std::make_shared<RobustDubinsStateSpace>(5.0);
        const auto a = state(space, 36.246746671861978, 28.56439226215933, 0.53445018010321732);
        const auto b = state(space, 55.32335788659271, 51.205994931942257, -2.3007762884812939);
        const double length = space->distance(a.get(), b.get());
        EXPECT_TRUE(std::isfinite(length));
        EXPECT_GE(length, std::hypot(b->getX() - a->getX(), b->getY() - a->getY()));
    }

    TEST(RobustDubins, PathsEndAtTheGoalAndAreAtLeastTheChord)
    {
        auto space = std::make_shared<RobustDubinsStateSpace>(3.0);
        std::mt19937 rng(4);
        std::uniform_real_distribution<double> xy(-30.0, 30.0);
        std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
        ob::ScopedState<ob::SE2StateSpace> end(space);
        for (int trial = 0; trial < 2000; ++trial)
        {
            const auto a = state(space, xy(rng), xy(rng), yaw(rng));
            const auto b = state(space, xy(rng), xy(rng), yaw(rng));
            const double length = space->distance(a.get(), b.get());
            ASSERT_GE(length, std::hypot(b->getX() - a->getX(), b->getY() - a->getY()) - 1e-9);
            ASSERT_LE(length, std::hypot(b->getX() - a->getX(), b->getY() - a->getY()) + 4.0 * M_PI * 3.0);
            space->interpolate(a.get(), b.get(), 1.0 - 1e-12, end.get());
            ASSERT_NEAR(end->getX(), b->getX(), 1e-6);
            ASSERT_NEAR(end->getY(), b->getY(), 1e-6);
            ASSERT_NEAR(std::abs(wrapAngle(end->getYaw() - b->getYaw())), 0.0, 1e-6);
        }
    }

    TEST(PlanarCurveModel, RecognisesSpacesAndTheirRadii)
    {
        EXPECT_EQ(PlanarCurveModel(std::make_shared<ob::SE2StateSpace>()).kind(), CurveKind::Straight);
        const PlanarCurveModel dubins(std::make_shared<RobustDubinsStateSpace>(4.0));
        EXPECT_EQ(dubins.kind(), CurveKind::Dubins);
        EXPECT_DOUBLE_EQ(dubins.turningRadius(), 4.0);
        const PlanarCurveModel rs(std::make_shared<ob::ReedsSheppStateSpace>(2.5));
        EXPECT_EQ(rs.kind(), CurveKind::ReedsShepp);
        EXPECT_NEAR(rs.turningRadius(), 2.5, 1e-12);
    }

    TEST(PlanarCurveModel, SamplesByArcLengthAndHeading)
    {
        auto space = std::make_shared<RobustDubinsStateSpace>(2.0);
        const PlanarCurveModel model(space);
        // A quarter circle to the left: length pi.
        const auto a = state(space, 0.0, 0.0, 0.0);
        const auto b = state(space, 2.0, 2.0, M_PI / 2);
        EXPECT_NEAR(model.length(a.get(), b.get()), M_PI, 1e-9);
        std::vector<Pose2D> poses;
        model.sample(a.get(), b.get(), 0.1, 0.0, poses);
        ASSERT_EQ(poses.size(), 33U);  // ceil(pi / 0.1) segments
        for (std::size_t i = 1; i < poses.size(); ++i)
        {
            EXPECT_NEAR(std::hypot(poses[i].x - 2.0 * 0.0, poses[i].y - 2.0), 2.0, 1e-9);  // on the circle
            EXPECT_LE(std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y), 0.1 + 1e-9);
        }
        // An SE2 rotation in place is sampled by heading.
        auto se2 = std::make_shared<ob::SE2StateSpace>();
        const PlanarCurveModel straight(se2);
        poses.clear();
        straight.sample(state(se2, 1, 1, 0).get(), state(se2, 1, 1, 1.0).get(), 0.1, 0.25, poses);
        EXPECT_EQ(poses.size(), 5U);
        EXPECT_DOUBLE_EQ(straight.length(state(se2, 1, 1, 0).get(), state(se2, 1, 1, 1.0).get()), 0.0);
    }

    TEST(WrapAngle, UsesOmplsRange)
    {
        EXPECT_DOUBLE_EQ(wrapAngle(M_PI), -M_PI);
        EXPECT_DOUBLE_EQ(wrapAngle(-M_PI), -M_PI);
        EXPECT_NEAR(wrapAngle(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-12);
        EXPECT_NEAR(wrapAngle(0.25), 0.25, 1e-15);
    }

    TEST(SetPose, WrapsTheYawIntoTheSpacesBounds)
    {
        auto space = std::make_shared<ob::ReedsSheppStateSpace>(2.0);
        ob::RealVectorBounds bounds(2);
        bounds.setLow(-10);
        bounds.setHigh(10);
        space->setBounds(bounds);
        ob::ScopedState<ob::SE2StateSpace> s(space);
        for (const double yaw : {-3.141592654, 3.15, M_PI, 7.0, -7.0})
        {
            setPose(s.get(), Pose2D{1.0, -2.0, yaw});
            EXPECT_TRUE(space->satisfiesBounds(s.get())) << yaw;
            EXPECT_NEAR(std::cos(s->getYaw()), std::cos(yaw), 1e-9) << yaw;
            EXPECT_NEAR(std::sin(s->getYaw()), std::sin(yaw), 1e-9) << yaw;
            EXPECT_EQ(s->getX(), 1.0);
            EXPECT_EQ(s->getY(), -2.0);
        }
    }
}  // namespace trav::curves
