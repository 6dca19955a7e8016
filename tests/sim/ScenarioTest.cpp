#include "SimTestSupport.h"

#include "trav/sim/Scenario.h"
#include "trav/sim/SurfaceClass.h"

#include <set>

namespace trav::sim::test
{
    TEST(Scenario, EveryNameRoundTrips)
    {
        for (const Scenario scenario : kAllScenarios)
            EXPECT_EQ(parseScenario(toString(scenario)), scenario);
        EXPECT_STREQ(toString(Scenario::MountainRoad), "mountain-road");
        EXPECT_STREQ(toString(Scenario::MaterialSwitch), "material-switch");
    }

    TEST(Scenario, UnknownNameIsAnInputErrorNamingTheOption)
    {
        const std::string message = inputErrorOf([] { parseScenario("desert"); });
        EXPECT_NE(message.find("scenario"), std::string::npos) << message;
        EXPECT_NE(message.find("desert"), std::string::npos) << message;
        EXPECT_NE(message.find("offroad-winter"), std::string::npos) << message;
        EXPECT_THROW(parseScenario("Paved"), InputError);
    }

    TEST(SurfaceClass, TraversabilityIsAsDocumented)
    {
        const std::set<SurfaceClass> traversable = {
            SurfaceClass::Asphalt, SurfaceClass::Concrete,   SurfaceClass::Gravel,
            SurfaceClass::Dirt,    SurfaceClass::ShortGrass, SurfaceClass::ShallowMud,
            SurfaceClass::Snow,    SurfaceClass::Kerb,       SurfaceClass::Bump};
        std::set<std::string> names;
        for (int i = 0; i < kSurfaceClassCount; ++i)
        {
            const auto surface = static_cast<SurfaceClass>(i);
            EXPECT_EQ(isTraversableClass(surface), traversable.count(surface) == 1) << toString(surface);
            EXPECT_GE(lidarReflectivity(surface), 0.0);
            EXPECT_LE(lidarReflectivity(surface), 1.0);
            names.insert(toString(surface));
        }
        EXPECT_EQ(names.size(), static_cast<std::size_t>(kSurfaceClassCount));
        EXPECT_FALSE(isObjectClass(SurfaceClass::TallGrass));
        EXPECT_TRUE(isObjectClass(SurfaceClass::Fence));
    }
}  // namespace trav::sim::test
