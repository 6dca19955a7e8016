// The validity checker and the motion validator against brute force.
#include "PluginTestMaps.h"

#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/base/spaces/DubinsStateSpace.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace trav::plugin
{
    namespace ob = ompl::base;
    using test::se2State;

    namespace
    {
        // Does the closed square of a cell intersect the rectangle? Separating-axis test on the two
        // rectangle axes and the two grid axes: independent of the rasteriser under test.
        bool squareIntersectsFootprint(const GridGeometry &g, const CellIndex &cell, const VehicleFootprint &fp,
                                       const curves::Pose2D &pose)
        {
            const auto corners = fp.corners(pose.x, pose.y, pose.yaw);
            const Eigen::Vector2d c = g.cellCenter(cell);
            const double h = g.resolution() / 2.0;
            std::array<Eigen::Vector2d, 4> square = {Eigen::Vector2d(c.x() - h, c.y() - h), Eigen::Vector2d(c.x() + h, c.y() - h),
                                                     Eigen::Vector2d(c.x() + h, c.y() + h), Eigen::Vector2d(c.x() - h, c.y() + h)};
            const Eigen::Vector2d axes[4] = {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                             Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw)),
                                             Eigen::Vector2d(-std::sin(pose.yaw), std::cos(pose.yaw))};
            for (const auto &axis : axes)
            {
                double a_lo = 1e300, a_hi = -1e300, b_lo = 1e300, b_hi = -1e300;
                for (const auto &p : corners)
                {
                    a_lo = std::min(a_lo, p.dot(axis));
                    a_hi = std::max(a_hi, p.dot(axis));
                }
                for (const auto &p : square)
                {
                    b_lo = std::min(b_lo, p.dot(axis));
                    b_hi = std::max(b_hi, p.dot(axis));
                }
                if (a_hi < b_lo - 1e-9 || b_hi < a_lo - 1e-9)
                    return false;
            }
            return true;
        }

        std::shared_ptr<TraversabilityMap> mapWithObstacles(unsigned seed, double density)
        {
            auto map = test::uniformMap(0.2, 150, 0.9F);
            std::mt19937 rng(seed);
            std::bernoulli_distribution obstacle(density);
            for (int y = 0; y < 150; ++y)
                for (int x = 0; x < 150; ++x)
                    if (obstacle(rng))
                        map->setObserved({x, y}, 0.0F, true);
            return map;
        }
    }  // namespace

    TEST(ValidityChecker, FootprintTouchingALethalCellIsInvalidWhileItsCentreIsFree)
    {
        auto map = test::uniformMap(0.2, 150, 1.0F);
        PlanningOptions options;  // 4.5 m x 2 m, rear overhang 1 m
        // Vehicle at (10, 10) heading +x: body spans x in [9, 13.5], y in [9, 11]. One lethal cell just
        // inside the front-left corner, none near the reference point or the centre.
        const CellIndex corner_cell = map->geometry().cellOf({13.45, 10.85});
        map->setObserved(corner_cell, 0.0F, true);
        CostLayer layer(map);
        auto planning = makeTraversabilityPlanning(layer, options);
        const auto &space = planning.setup->getStateSpace();
        EXPECT_FALSE(planning.checker->isValid(se2State(space, 10.0, 10.0, 0.0).get()));
        EXPECT_NE(planning.checker->explainInvalid(se2State(space, 10.0, 10.0, 0.0).get()).find("lethal"),
                  std::string::npos);
        // Backed off by 0.3 m the corner clears it.
        EXPECT_TRUE(planning.checker->isValid(se2State(space, 9.7, 10.0, 0.0).get()));
        // Turned by 90 degrees the body is elsewhere.
        EXPECT_TRUE(planning.checker->isValid(se2State(space, 10.0, 10.0, M_PI / 2).get()));
        EXPECT_EQ(planning.context->map().blockedReason(corner_cell), "lethal");
    }

    TEST(ValidityChecker, AgreesWithBruteForceAndClearanceMatches)
    {
        CostLayer layer(mapWithObstacles(21, 0.004));
        auto planning = makeTraversabilityPlanning(layer, PlanningOptions{});
        const PlanningMap &pm = planning.context->map();
        const GridGeometry &g = pm.geometry();
        const VehicleFootprint fp = pm.options().footprint;
        std::mt19937 rng(22);
        std::uniform_real_distribution<double> coordinate(4.0, 26.0);
        std::uniform_real_distribution<double> angle(-M_PI, M_PI);
        std::vector<CellIndex> blocked_cells;
        for (int y = 0; y < g.sizeY(); ++y)
            for (int x = 0; x < g.sizeX(); ++x)
                if (pm.blockedLayer()(x, y) != 0)
                    blocked_cells.push_back({x, y});
        int valid_count = 0;
        for (int trial = 0; trial < 400; ++trial)
        {
            const curves::Pose2D pose{coordinate(rng), coordinate(rng), angle(rng)};
            bool touches = false;
            double brute_clearance = std::numeric_limits<double>::infinity();
            const CellIndex lo = g.cellOf({pose.x - 4.0, pose.y - 4.0});
            const CellIndex hi = g.cellOf({pose.x + 4.0, pose.y + 4.0});
            for (int y = lo.y; y <= hi.y; ++y)
                for (int x = lo.x; x <= hi.x; ++x)
                {
                    if (!squareIntersectsFootprint(g, {x, y}, fp, pose))
                        continue;
                    touches = touches || pm.blockedLayer()(x, y) != 0;
                    for (const CellIndex &b : blocked_cells)
                        brute_clearance = std::min(brute_clearance, g.resolution() * std::hypot(b.x - x, b.y - y));
                }
            ASSERT_EQ(pm.isPoseValid(pose), !touches) << "pose " << pose.x << ", " << pose.y << ", " << pose.yaw;
            ASSERT_NEAR(pm.clearance(pose), brute_clearance, 1e-5);
            valid_count += touches ? 0 : 1;
        }
        // Both outcomes were exercised.
        EXPECT_GT(valid_count, 40);
        EXPECT_LT(valid_count, 360);
    }

    TEST(ValidityChecker, UnknownCellsFollowThePolicy)
    {
        auto map = test::uniformMap(0.2, 100, 1.0F);
        map->setUnobserved(map->geometry().cellOf({10.0, 10.5}));
        CostLayer layer(map);
        PlanningOptions forbid;
        PlanningOptions allow;
        allow.unknown_policy = UnknownPolicy::AllowAtCost;
        auto strict = makeTraversabilityPlanning(layer, forbid);
        auto lenient = makeTraversabilityPlanning(layer, allow);
        const auto s = se2State(strict.setup->getStateSpace(), 9.0, 10.0, 0.0);
        EXPECT_FALSE(strict.checker->isValid(s.get()));
        EXPECT_TRUE(lenient.checker->isValid(s.get()));
        // Off the map: out of the space's bounds for both.
        const auto outside = se2State(strict.setup->getStateSpace(), -1.0, 10.0, 0.0);
        EXPECT_FALSE(strict.checker->isValid(outside.get()));
        EXPECT_NE(strict.checker->explainInvalid(outside.get()).find("outside the map bounds"), std::string::npos);
        // Near the edge, the body hanging off the map: forbidden only under Forbid.
        const auto edge = se2State(strict.setup->getStateSpace(), 19.0, 10.0, 0.0);
        EXPECT_FALSE(strict.checker->isValid(edge.get()));
        EXPECT_TRUE(lenient.checker->isValid(edge.get()));
        // Unknown cells cost c(unknown_probability) = 1 + 4 * 0.5 when allowed.
        EXPECT_DOUBLE_EQ(lenient.objective->stateCost(se2State(lenient.setup->getStateSpace(), 10.0, 10.5, 0).get()).value(), 3.0);
    }

    TEST(MotionValidator, ChecksTheWholeCurveWhereOmplUnderSamples)
    {
        // A thin wall that a long Dubins U-turn crosses far from its chord. OMPL 1.5.2's own
        // DubinsMotionValidator samples by validSegmentCount() (SE(2) distance) and can step over it;
        // the curve validator must not.
        auto map = test::uniformMap(0.2, 300, 1.0F);
        for (int y = 0; y < 300; ++y)
            map->setObserved({150, y}, 0.0F, true);  // the wall x in [30, 30.2)
        CostLayer layer(map);
        PlanningOptions options;
        options.turning_radius = 8.0;
        options.footprint = {0.4, 0.4, 0.2};
        auto planning = makeTraversabilityPlanning(layer, options);
        const auto &space = planning.setup->getStateSpace();
        const auto a = se2State(space, 24.0, 20.0, 0.0);
        const auto b = se2State(space, 24.0, 36.0, M_PI);  // left U-turn reaching x = 32
        ASSERT_TRUE(planning.checker->isValid(a.get()));
        ASSERT_TRUE(planning.checker->isValid(b.get()));
        EXPECT_FALSE(planning.motion_validator->checkMotion(a.get(), b.get()));
        std::pair<ob::State *, double> last_valid(space->allocState(), 0.0);
        EXPECT_FALSE(planning.motion_validator->checkMotion(a.get(), b.get(), last_valid));
        EXPECT_GT(last_valid.second, 0.0);
        EXPECT_LT(last_valid.second, 0.5);
        EXPECT_TRUE(planning.checker->isValid(last_valid.first));
        space->freeState(last_valid.first);
        // A motion clear of the wall passes.
        const auto c = se2State(space, 10.0, 20.0, 0.0);
        const auto d = se2State(space, 20.0, 22.0, 0.3);
        EXPECT_TRUE(planning.motion_validator->checkMotion(c.get(), d.get()));
    }
}  // namespace trav::plugin
