#include "IoTestSupport.h"

#include "trav/io/CostmapExport.h"
#include "trav/io/MapServerIO.h"

#include <gtest/gtest.h>

#include <cmath>

namespace trav::io
{
    namespace
    {
        using test::expectInputError;
        using test::TempDir;

        /// 5 x 5 cells of 0.5 m; lethal centre (2, 2); unobserved (0, 0) and (3, 3); p = 0.5 at (4, 4),
        /// p = 0.25 at (4, 0), p = 1 elsewhere.
        TraversabilityMap ringMap()
        {
            TraversabilityMap map(GridGeometry(0.5, {0, 0}, 5, 5));
            for (int y = 0; y < 5; ++y)
                for (int x = 0; x < 5; ++x)
                    map.setObserved({x, y}, 1.0F);
            map.setObserved({2, 2}, 0.0F, true);
            map.setUnobserved({0, 0});
            map.setUnobserved({3, 3});
            map.setObserved({4, 4}, 0.5F);
            map.setObserved({4, 0}, 0.25F);
            return map;
        }

        CostmapExportOptions radius(double r)
        {
            CostmapExportOptions options;
            options.inscribed_radius = r;
            return options;
        }
    }  // namespace

    TEST(Costmap, TraversabilityCostIsMonotone)
    {
        EXPECT_EQ(traversabilityCost(1.0F), 0);
        EXPECT_EQ(traversabilityCost(0.0F), 252);
        EXPECT_EQ(traversabilityCost(0.5F), 126);
        EXPECT_EQ(traversabilityCost(0.25F), 189);
        EXPECT_EQ(traversabilityCost(0.999F), 0);  // round(0.252)
        for (int i = 1; i <= 1000; ++i)
            EXPECT_LE(traversabilityCost(i / 1000.0F), traversabilityCost((i - 1) / 1000.0F));
    }

    TEST(Costmap, ValuesWithoutInflation)
    {
        const Nav2CostLayer costs = costmapValues(ringMap());
        EXPECT_EQ(costs(2, 2), 254);
        EXPECT_EQ(costs(0, 0), 255);
        EXPECT_EQ(costs(3, 3), 255);
        EXPECT_EQ(costs(4, 4), 126);
        EXPECT_EQ(costs(4, 0), 189);
        EXPECT_EQ(costs(2, 1), 0);
        EXPECT_EQ(costs(1, 1), 0);
    }

    TEST(Costmap, InscribedRingByCentreDistance)
    {
        // One cell (0.5 m): the four edge neighbours only.
        const Nav2CostLayer one = costmapValues(ringMap(), radius(0.5));
        for (const auto &[x, y] : {std::pair{1, 2}, {3, 2}, {2, 1}, {2, 3}})
            EXPECT_EQ(one(x, y), 253) << x << ", " << y;
        EXPECT_EQ(one(1, 1), 0);
        EXPECT_EQ(one(2, 2), 254);
        // 0.75 m: the diagonals (0.707 m) too, but the unobserved diagonal stays unknown.
        const Nav2CostLayer diagonal = costmapValues(ringMap(), radius(0.75));
        EXPECT_EQ(diagonal(1, 1), 253);
        EXPECT_EQ(diagonal(3, 1), 253);
        EXPECT_EQ(diagonal(1, 3), 253);
        EXPECT_EQ(diagonal(3, 3), 255);
        EXPECT_EQ(diagonal(0, 2), 0);  // 1.0 m away
        // Exactly two cells (1.0 m) reaches (0, 2), not (0, 1) at 1.118 m.
        const Nav2CostLayer two = costmapValues(ringMap(), radius(1.0));
        EXPECT_EQ(two(0, 2), 253);
        EXPECT_EQ(two(2, 4), 253);
        EXPECT_EQ(two(0, 1), 0);
        EXPECT_EQ(two(4, 4), 126);            // 1.414 m away keeps its cost
        EXPECT_EQ((two == 253).count(), 11);  // 12 cells within 1 m, less the unobserved (3, 3)
    }

    TEST(Costmap, InflationFromLargeLethalAreasMatchesBruteForce)
    {
        TraversabilityMap map(GridGeometry(0.2, {0, 0}, 30, 20));
        for (int y = 0; y < 20; ++y)
            for (int x = 0; x < 30; ++x)
            {
                const bool block =
                    (x >= 5 && x < 15 && y >= 4 && y < 12) || (x - 22) * (x - 22) + (y - 10) * (y - 10) < 9;
                map.setObserved({x, y}, 0.8F, block);
            }
        const double r = 0.7;
        const Nav2CostLayer costs = costmapValues(map, radius(r));
        for (int y = 0; y < 20; ++y)
            for (int x = 0; x < 30; ++x)
            {
                if (map.lethal({x, y}))
                    continue;
                bool near = false;
                for (int v = 0; v < 20; ++v)
                    for (int u = 0; u < 30; ++u)
                        near = near || (map.lethal({u, v}) && 0.2 * std::hypot(u - x, v - y) <= r);
                EXPECT_EQ(costs(x, y), near ? 253 : traversabilityCost(0.8F)) << x << ", " << y;
            }
    }

    TEST(Costmap, ExportReadsBackThroughTheMapServerLoader)
    {
        TempDir dir;
        const TraversabilityMap map = ringMap();
        exportNav2Costmap(map, dir.file("cost.yaml"), radius(0.5));
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"cost.png", "cost.yaml"}));
        const MapServerMetadata metadata = loadMapServerYaml(dir.file("cost.yaml"));
        EXPECT_EQ(metadata.mode, MapMode::Scale);
        EXPECT_TRUE(metadata.negate);
        EXPECT_EQ(metadata.occupied_thresh, 1.0);
        EXPECT_EQ(metadata.free_thresh, 0.0);

        const OccupancyGrid grid = loadMapServerOccupancy(dir.file("cost.yaml"));
        EXPECT_EQ(grid.geometry, map.geometry());
        EXPECT_EQ(grid.values(2, 2), 100);  // lethal 254 -> occupied
        EXPECT_EQ(grid.values(0, 0), -1);   // unknown 255 (transparent) -> unknown
        EXPECT_EQ(grid.values(2, 1), 99);   // inscribed 253 -> rint(99.2)
        EXPECT_EQ(grid.values(1, 1), 0);    // free 0 -> free
        EXPECT_EQ(grid.values(4, 4), 49);   // 126 -> rint(49.41)
        EXPECT_EQ(grid.values(4, 0), 74);   // 189 -> rint(74.12)
        const Nav2CostLayer costs = costmapValues(map, radius(0.5));
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 5; ++x)
            {
                const int c = costs(x, y);
                const int expected = c == 255 ? -1 : static_cast<int>(std::rint(100.0 * c / 255.0));
                EXPECT_EQ(grid.values(x, y), expected) << x << ", " << y;
            }
        // The exact costs are the image's grey values.
        const RawImageLayer raw = loadRawImageLayer(dir.file("cost.yaml"));
        EXPECT_TRUE((raw.values == costs).all());
    }

    TEST(Costmap, BadOptionsAndFailedWrites)
    {
        TempDir dir;
        expectInputError([&] { costmapValues(ringMap(), radius(-1.0)); }, {"inscribed_radius"});
        expectInputError([&] { costmapValues(ringMap(), radius(std::nan(""))); }, {"inscribed_radius"});
        expectInputError([&] { exportNav2Costmap(ringMap(), dir.file("c.yaml"), radius(INFINITY)); },
                         {"c.yaml", "inscribed_radius"});
        expectInputError([&] { exportNav2Costmap(ringMap(), dir.file("none/c.yaml")); }, {"none"});
        EXPECT_TRUE(dir.entries().empty());
    }
}  // namespace trav::io
