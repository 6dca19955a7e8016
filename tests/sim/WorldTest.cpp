#include "SimTestSupport.h"

#include "trav/io/MapServerIO.h"
#include "trav/sim/World.h"

#include <cmath>
#include <map>
#include <random>
#include <set>

namespace trav::sim::test
{
    namespace
    {
        /// Points on the route's corridor: every centreline sample at lateral offsets inside half_width.
        std::vector<Eigen::Vector2d> corridorPoints(const Route &route, double margin)
        {
            std::vector<Eigen::Vector2d> points;
            for (const RoutePoint &point : route.points)
            {
                const Eigen::Vector2d left(-std::sin(point.heading), std::cos(point.heading));
                for (double u = -1.0; u <= 1.0; u += 0.25)
                    points.push_back(point.xy + u * (route.half_width - margin) * left);
            }
            return points;
        }

        /// The surface classes seen from straight above within `reach` [m] of the route.
        std::set<SurfaceClass> classesNearRoute(const World &world, double reach)
        {
            std::set<SurfaceClass> seen;
            const Route &route = world.route();
            for (std::size_t i = 0; i < route.points.size(); i += 4)
            {
                const RoutePoint &point = route.points[i];
                const Eigen::Vector2d left(-std::sin(point.heading), std::cos(point.heading));
                for (double u = -reach; u <= reach; u += 0.5)
                {
                    const Eigen::Vector2d p = point.xy + u * left;
                    seen.insert(world.materialAt(p.x(), p.y()));
                    RaycastOptions options;
                    options.colour = false;
                    if (const auto hit = world.raycast({p.x(), p.y(), world.heightAt(p.x(), p.y()) + 30.0}, {0, 0, -1},
                                                       60.0, options))
                        seen.insert(hit->surface);
                }
            }
            return seen;
        }

        void expectConsistentLayout(const World &world)
        {
            const WorldBounds &bounds = world.bounds();
            EXPECT_GE(bounds.max_x - bounds.min_x, 200.0);
            EXPECT_GE(bounds.max_y - bounds.min_y, 200.0);
            const Route &route = world.route();
            EXPECT_GT(route.length, 250.0);
            EXPECT_GE(route.min_radius, 20.0);
            EXPECT_GE(route.half_width, 2.0);
            for (const RoutePoint &point : route.points)
            {
                // the whole BEV (+-30 m) around the route lies inside the world
                ASSERT_TRUE(bounds.contains(point.xy.x() + 30.0, point.xy.y() + 30.0));
                ASSERT_TRUE(bounds.contains(point.xy.x() - 30.0, point.xy.y() - 30.0));
                ASSERT_TRUE(std::isfinite(world.heightAt(point.xy.x(), point.xy.y())));
            }
            EXPECT_FALSE(world.objects().empty());
            EXPECT_EQ(world.groundTruthAt(bounds.max_x + 1.0, 0.0), GroundTruth::Unknown);
            EXPECT_EQ(world.groundTruthAt(0.0, bounds.min_y - 0.5), GroundTruth::Unknown);
        }

        void expectTraversableCorridor(const World &world)
        {
            int blocked = 0;
            for (const Eigen::Vector2d &p : corridorPoints(world.route(), 0.2))
                if (!world.isTraversable(p.x(), p.y()))
                {
                    if (++blocked <= 5)
                        ADD_FAILURE() << "corridor point (" << p.x() << ", " << p.y()
                                      << ") is not traversable: material " << toString(world.materialAt(p.x(), p.y()))
                                      << ", slope " << world.slopeAt(p.x(), p.y()) * 180.0 / 3.14159265358979 << " deg";
                }
            EXPECT_EQ(blocked, 0);
        }

        void expectGroundTruthFromMaterialAndSlope(const World &world)
        {
            std::mt19937 engine(5);
            const WorldBounds &b = world.bounds();
            std::map<GroundTruth, int> counts;
            for (int i = 0; i < 20000; ++i)
            {
                const double x = b.min_x + (b.max_x - b.min_x) * (engine() / 4294967296.0);
                const double y = b.min_y + (b.max_y - b.min_y) * (engine() / 4294967296.0);
                const GroundTruth truth = world.groundTruthAt(x, y);
                ++counts[truth];
                if (!isTraversableClass(world.materialAt(x, y)) || world.slopeAt(x, y) > kMaxTraversableSlope)
                {
                    ASSERT_EQ(truth, GroundTruth::NonTraversable) << x << ", " << y;
                }
            }
            EXPECT_GT(counts[GroundTruth::Traversable], 2000);
            EXPECT_GT(counts[GroundTruth::NonTraversable], 2000);
            EXPECT_EQ(counts[GroundTruth::Unknown], 0);
        }

        void expectHazards(const World &world)
        {
            const std::set<SurfaceClass> seen = classesNearRoute(world, 30.0);
            std::vector<SurfaceClass> expected;
            switch (world.scenario())
            {
            case Scenario::Paved:
                expected = {SurfaceClass::Asphalt,    SurfaceClass::Concrete, SurfaceClass::ShortGrass,
                            SurfaceClass::Kerb,       SurfaceClass::Building, SurfaceClass::Wall,
                            SurfaceClass::TreeCanopy, SurfaceClass::Water};
                break;
            case Scenario::MountainRoad:
                expected = {SurfaceClass::Gravel, SurfaceClass::Dirt, SurfaceClass::Rock, SurfaceClass::Fence};
                break;
            case Scenario::OffroadSummer:
                expected = {SurfaceClass::Dirt,  SurfaceClass::ShortGrass, SurfaceClass::TallGrass,
                            SurfaceClass::Water, SurfaceClass::DeepMud,    SurfaceClass::ShallowMud,
                            SurfaceClass::Bush,  SurfaceClass::TreeCanopy};
                break;
            case Scenario::OffroadWinter:
                expected = {SurfaceClass::Snow,     SurfaceClass::TallGrass, SurfaceClass::Ice,
                            SurfaceClass::DeepSnow, SurfaceClass::Bush,      SurfaceClass::TreeCanopy};
                break;
            case Scenario::MaterialSwitch:
                expected = {SurfaceClass::Asphalt, SurfaceClass::Gravel,    SurfaceClass::Dirt,
                            SurfaceClass::Snow,    SurfaceClass::TallGrass, SurfaceClass::Water};
                break;
            }
            for (const SurfaceClass surface : expected)
                EXPECT_EQ(seen.count(surface), 1u) << toString(surface);
        }
    }  // namespace

    class ScenarioWorld : public ::testing::TestWithParam<Scenario>
    {
    };

    /// One world per scenario (building one takes a while): its layout, its corridor, its ground truth
    /// rules and its hazards.
    TEST_P(ScenarioWorld, IsConsistentTraversableAlongTheRouteAndHazardousBesideIt)
    {
        const World world = makeWorld(GetParam(), 3);
        {
            SCOPED_TRACE("layout");
            expectConsistentLayout(world);
        }
        {
            SCOPED_TRACE("corridor");
            expectTraversableCorridor(world);
        }
        {
            SCOPED_TRACE("ground truth rules");
            expectGroundTruthFromMaterialAndSlope(world);
        }
        {
            SCOPED_TRACE("hazards");
            expectHazards(world);
        }
    }

    INSTANTIATE_TEST_SUITE_P(Scenarios, ScenarioWorld, ::testing::ValuesIn(kAllScenarios), scenarioName);

    TEST(World, IsDeterministicPerSeed)
    {
        const World a = makeWorld(Scenario::OffroadSummer, 11);
        const World b = makeWorld(Scenario::OffroadSummer, 11);
        const World c = makeWorld(Scenario::OffroadSummer, 12);
        ASSERT_EQ(a.objects().size(), b.objects().size());
        for (std::size_t i = 0; i < a.objects().size(); ++i)
            ASSERT_EQ(a.objects()[i].centre, b.objects()[i].centre);
        int different = 0;
        for (int i = 0; i < 200; ++i)
        {
            const double x = -100.0 + i;
            const double y = 50.0 - 0.5 * i;
            ASSERT_EQ(a.heightAt(x, y), b.heightAt(x, y));
            ASSERT_EQ(a.materialAt(x, y), b.materialAt(x, y));
            different += a.heightAt(x, y) != c.heightAt(x, y);
        }
        EXPECT_GT(different, 150);
        EXPECT_NE(a.route().length, c.route().length);
    }

    TEST(World, WritesItsGroundTruthAsARawMapServerMap)
    {
        const World world = makeWorld(Scenario::Paved, 2);
        TempDir dir;
        writeWorldGroundTruth(world, dir.file("world_gt.yaml"));
        const io::RawImageLayer layer = io::loadRawImageLayer(dir.file("world_gt.yaml"));
        EXPECT_EQ(layer.metadata.mode, io::MapMode::Raw);
        EXPECT_DOUBLE_EQ(layer.metadata.resolution, 0.2);
        EXPECT_DOUBLE_EQ(layer.metadata.origin.x(), world.bounds().min_x);
        EXPECT_DOUBLE_EQ(layer.metadata.origin.y(), world.bounds().min_y);
        ASSERT_EQ(layer.values.rows(), 1200);
        ASSERT_EQ(layer.values.cols(), 1200);
        std::map<int, int> histogram;
        for (int x = 0; x < layer.values.rows(); x += 7)
            for (int y = 0; y < layer.values.cols(); y += 7)
            {
                const int value = layer.values(x, y);
                ++histogram[value];
                const double cx = world.bounds().min_x + (x + 0.5) * 0.2;
                const double cy = world.bounds().min_y + (y + 0.5) * 0.2;
                ASSERT_EQ(value, world.isTraversable(cx, cy) ? 255 : 0) << x << ", " << y;
            }
        EXPECT_EQ(histogram.size(), 2u);
    }
}  // namespace trav::sim::test
