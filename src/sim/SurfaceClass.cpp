#include "trav/sim/SurfaceClass.h"

namespace trav::sim
{
    namespace
    {
        /// Name, traversable, object, LiDAR reflectivity.
        struct ClassInfo
        {
            const char *name;
            bool traversable;
            bool object;
            double reflectivity;
        };

        constexpr ClassInfo kClasses[kSurfaceClassCount] = {
            {"asphalt", true, false, 0.12},     {"concrete", true, false, 0.35},    {"gravel", true, false, 0.30},
            {"dirt", true, false, 0.25},        {"short-grass", true, false, 0.45}, {"shallow-mud", true, false, 0.15},
            {"snow", true, false, 0.75},        {"tall-grass", false, false, 0.50}, {"deep-mud", false, false, 0.12},
            {"water", false, false, 0.03},      {"ice", false, false, 0.20},        {"deep-snow", false, false, 0.75},
            {"kerb", true, true, 0.40},         {"bump", true, true, 0.25},         {"tree-trunk", false, true, 0.30},
            {"tree-canopy", false, true, 0.50}, {"bush", false, true, 0.50},        {"rock", false, true, 0.35},
            {"fence", false, true, 0.40},       {"building", false, true, 0.40},    {"wall", false, true, 0.35},
        };

        const ClassInfo &infoOf(SurfaceClass surface)
        {
            return kClasses[static_cast<int>(surface)];
        }
    }  // namespace

    const char *toString(SurfaceClass surface)
    {
        return infoOf(surface).name;
    }

    bool isTraversableClass(SurfaceClass surface)
    {
        return infoOf(surface).traversable;
    }

    bool isObjectClass(SurfaceClass surface)
    {
        return infoOf(surface).object;
    }

    double lidarReflectivity(SurfaceClass surface)
    {
        return infoOf(surface).reflectivity;
    }
}  // namespace trav::sim
