#include "trav/io/RecordedMapIO.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace trav::io
{
    namespace
    {
        std::string bundledMap(const std::string &name)
        {
            return std::string(TRAV_SOURCE_DIR) + "/maps/" + name;
        }

        std::size_t countWhere(const TraversabilityMap &map, float lo, float hi)
        {
            const auto &p = map.probabilityLayer();
            return static_cast<std::size_t>(
                ((map.observedLayer() != 0) && (map.lethalLayer() == 0) && (p >= lo) && (p <= hi)).count());
        }

        /// Every ingredient the README promises is there.
        void expectOffroadIngredients(const TraversabilityMap &map)
        {
            const std::size_t cells = map.geometry().cellCount();
            EXPECT_GT(countWhere(map, 0.93F, 0.97F), cells / 100) << "dirt road";
            EXPECT_GT(countWhere(map, 0.6F, 0.8F), cells / 3) << "grass";
            EXPECT_GT(countWhere(map, 0.2F, 0.4F), cells / 100) << "rough patches";
            const auto lethal = static_cast<std::size_t>((map.lethalLayer() != 0).count());
            EXPECT_GT(lethal, cells / 200) << "obstacles and pond";
            EXPECT_LT(lethal, cells / 5);
            EXPECT_GT(cells - map.observedCount(), cells / 2000) << "unobserved region";
            EXPECT_LT(cells - map.observedCount(), cells / 20);
        }

        std::uintmax_t bundleBytes(const std::string &stem)
        {
            std::uintmax_t bytes = 0;
            for (const char *suffix : {".yaml", ".png", "_probability.png", "_lethal.png"})
                bytes += std::filesystem::file_size(bundledMap(stem + suffix));
            return bytes;
        }
    }  // namespace

    TEST(BundledMaps, Offroad300)
    {
        const TraversabilityMap map = loadMap(bundledMap("offroad_300.yaml"));
        EXPECT_EQ(map.geometry(), GridGeometry(0.2, {0.0, 0.0}, 300, 300));
        expectOffroadIngredients(map);
        EXPECT_LT(bundleBytes("offroad_300"), 150U * 1024U);
    }

    TEST(BundledMaps, OffroadLarge)
    {
        const TraversabilityMap map = loadMap(bundledMap("offroad_large.yaml"));
        EXPECT_EQ(map.geometry(), GridGeometry(0.2, {0.0, 0.0}, 1000, 1000));
        expectOffroadIngredients(map);
        EXPECT_LT(bundleBytes("offroad_large"), 600U * 1024U);
    }
}  // namespace trav::io
