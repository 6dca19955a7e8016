#include "SimTestSupport.h"

#include "trav/sim/World.h"

#include <cmath>

namespace trav::sim::test
{
    namespace
    {
        constexpr double kPi = 3.14159265358979323846;

        WorldObject box(SurfaceClass surface, const Eigen::Vector3d &centre, const Eigen::Vector3d &half,
                        double yaw = 0.0)
        {
            WorldObject object;
            object.shape = ObjectShape::Box;
            object.surface = surface;
            object.centre = centre;
            object.half_extents = half;
            object.yaw = yaw;
            return object;
        }

        World flatWorld(std::vector<WorldObject> objects = {}, double height = 0.0,
                        SurfaceClass ground = SurfaceClass::Asphalt)
        {
            FlatWorldSpec spec;
            spec.height = height;
            spec.ground = ground;
            spec.objects = std::move(objects);
            return makeFlatWorld(spec);
        }
    }  // namespace

    TEST(Raycast, FlatGroundIsHitAtTheAnalyticDistance)
    {
        const World world = flatWorld({}, 2.0);
        const auto down = world.raycast({1.0, 2.0, 10.0}, {0.0, 0.0, -1.0}, 50.0);
        ASSERT_TRUE(down);
        EXPECT_NEAR(down->distance, 8.0, 1e-6);
        EXPECT_NEAR(down->normal.z(), 1.0, 1e-9);
        EXPECT_EQ(down->surface, SurfaceClass::Asphalt);
        EXPECT_FALSE(down->object);
        for (const double elevation_deg : {-2.0, -5.0, -12.0, -25.0, -60.0})
            for (const double azimuth : {0.0, 1.0, 2.5, 4.0})
            {
                const double elevation = elevation_deg * kPi / 180.0;
                const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth),
                                                std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
                const auto hit = world.raycast({0.0, 0.0, 3.8}, direction, 100.0);
                ASSERT_TRUE(hit) << elevation_deg;
                EXPECT_NEAR(hit->distance, 1.8 / std::sin(-elevation), 1e-4) << elevation_deg << " " << azimuth;
                EXPECT_NEAR(hit->point.z(), 2.0, 1e-5);
            }
    }

    TEST(Raycast, MissesReturnNothing)
    {
        const World world = flatWorld();
        EXPECT_FALSE(world.raycast({0.0, 0.0, 2.0}, {0.3, 0.1, 1.0}, 100.0));
        EXPECT_FALSE(world.raycast({0.0, 0.0, 2.0}, {1.0, 0.0, -0.1}, 15.0));  // the ground is 20 m away
        EXPECT_TRUE(world.raycast({0.0, 0.0, 2.0}, {1.0, 0.0, -0.1}, 25.0));
        EXPECT_FALSE(world.raycast({0.0, 0.0, 2.0}, {0.0, 0.0, 0.0}, 25.0));
    }

    TEST(Raycast, BoxesAreHitAtTheAnalyticDistance)
    {
        const World world = flatWorld({box(SurfaceClass::Wall, {10.0, 0.0, 1.0}, {1.0, 2.0, 1.0}),
                                       box(SurfaceClass::Building, {0.0, 20.0, 2.0}, {1.0, 1.0, 2.0}, kPi / 4.0)});
        const auto front = world.raycast({0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, 50.0);
        ASSERT_TRUE(front);
        EXPECT_NEAR(front->distance, 9.0, 1e-9);
        EXPECT_TRUE(front->object);
        EXPECT_EQ(front->surface, SurfaceClass::Wall);
        EXPECT_NEAR(front->normal.x(), -1.0, 1e-9);
        const auto top = world.raycast({10.5, 0.5, 5.0}, {0.0, 0.0, -1.0}, 50.0);
        ASSERT_TRUE(top);
        EXPECT_NEAR(top->distance, 3.0, 1e-9);
        EXPECT_NEAR(top->normal.z(), 1.0, 1e-9);
        const auto corner = world.raycast({0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}, 50.0);  // the yawed box's corner
        ASSERT_TRUE(corner);
        EXPECT_NEAR(corner->distance, 20.0 - std::sqrt(2.0), 1e-9);
        EXPECT_EQ(corner->surface, SurfaceClass::Building);
    }

    TEST(Raycast, CylindersAndEllipsoidsAreHitAtTheAnalyticDistance)
    {
        WorldObject trunk;
        trunk.shape = ObjectShape::Cylinder;
        trunk.surface = SurfaceClass::TreeTrunk;
        trunk.centre = {5.0, 0.0, 2.0};
        trunk.half_extents = {0.5, 0.5, 2.0};
        WorldObject rock;
        rock.shape = ObjectShape::Ellipsoid;
        rock.surface = SurfaceClass::Rock;
        rock.centre = {0.0, -10.0, 1.0};
        rock.half_extents = {1.0, 2.0, 1.0};
        const World world = flatWorld({trunk, rock});
        const auto first = world.raycast({0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, 50.0);
        ASSERT_TRUE(first);
        EXPECT_NEAR(first->distance, 4.5, 1e-9);
        EXPECT_EQ(first->surface, SurfaceClass::TreeTrunk);
        const auto second = world.raycast({0.0, 0.0, 1.0}, {0.0, -1.0, 0.0}, 50.0);
        ASSERT_TRUE(second);
        EXPECT_NEAR(second->distance, 8.0, 1e-9);
        EXPECT_NEAR(second->normal.y(), 1.0, 1e-9);
        const auto cap = world.raycast({5.2, 0.1, 9.0}, {0.0, 0.0, -1.0}, 50.0);
        ASSERT_TRUE(cap);
        EXPECT_NEAR(cap->distance, 5.0, 1e-9);
    }

    TEST(Raycast, LidarRaysPartlyPenetrateTallGrass)
    {
        const World world = flatWorld({}, 0.0, SurfaceClass::TallGrass);
        int inside = 0;
        int near_top = 0;
        const int rays = 400;
        for (int i = 0; i < rays; ++i)
        {
            RaycastOptions options;
            options.seed = static_cast<std::uint64_t>(i);
            const double x = 0.25 * i - 50.0;
            const auto hit = world.raycast({x, 3.0, 3.0}, {0.0, 0.3, -1.0}, 20.0, options);
            ASSERT_TRUE(hit);
            const double top = world.vegetationHeightAt(hit->point.x(), hit->point.y());
            ASSERT_GE(top, 0.5);
            const double depth = top - hit->point.z();
            inside += depth > 0.2;
            near_top += depth < 0.2;
        }
        EXPECT_GT(inside, rays / 5);
        EXPECT_GT(near_top, rays / 5);
    }

    TEST(Raycast, GroundTruthMarksObstructingFootprints)
    {
        WorldObject canopy;
        canopy.shape = ObjectShape::Ellipsoid;
        canopy.surface = SurfaceClass::TreeCanopy;
        canopy.centre = {-10.0, 0.0, 5.0};
        canopy.half_extents = {2.0, 2.0, 2.0};  // bottom at 3 m: a car passes under it
        const World world = flatWorld({box(SurfaceClass::Rock, {10.0, 0.0, 0.5}, {1.0, 1.0, 0.5}),
                                       box(SurfaceClass::Wall, {0.0, 10.0, 1.0}, {3.0, 0.05, 1.0}),
                                       box(SurfaceClass::Kerb, {0.0, -10.0, 0.04}, {3.0, 0.1, 0.05}), canopy});
        EXPECT_EQ(world.groundTruthAt(10.5, 0.5), GroundTruth::NonTraversable);
        EXPECT_EQ(world.groundTruthAt(11.2, 0.0), GroundTruth::Traversable);
        EXPECT_EQ(world.groundTruthAt(1.0, 10.12), GroundTruth::NonTraversable);  // thin wall widened to 0.15 m
        EXPECT_EQ(world.groundTruthAt(1.0, 10.2), GroundTruth::Traversable);
        EXPECT_EQ(world.groundTruthAt(0.0, -10.0), GroundTruth::Traversable);  // kerbs are traversable
        EXPECT_EQ(world.groundTruthAt(-10.0, 0.0), GroundTruth::Traversable);  // under a high canopy
        EXPECT_EQ(world.groundTruthAt(0.0, 0.0), GroundTruth::Traversable);
        EXPECT_THROW(flatWorld({box(SurfaceClass::Asphalt, {0.0, 0.0, 0.0}, {1.0, 1.0, 1.0})}), InputError);
    }
}  // namespace trav::sim::test
