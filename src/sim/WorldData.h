#pragma once
/// \file
/// \brief The data of a World (private): grids, patches, objects, route, lighting and the scenario's recipe.

#include "NodeGrid.h"

#include "trav/sim/World.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

namespace trav::sim::detail
{
    /// \brief How the natural terrain is shaped.
    enum class TerrainStyle
    {
        Flat,     ///< constant height (test worlds)
        Gentle,   ///< low relief with a few steep embankments (paved)
        Rolling,  ///< hills, steep knolls (off-road)
        Mountain  ///< a mountain whose flank the route contours
    };

    /// \brief What the road surface and its shoulders are.
    enum class RoadStyle
    {
        Plain,           ///< the flat world's ground material
        Asphalt,         ///< asphalt, concrete sidewalks behind kerbs
        MountainGravel,  ///< gravel with dirt patches, gravel shoulder
        DirtTrack,       ///< two dirt ruts with a grass centre strip, puddles of shallow mud
        SnowTrack,       ///< compacted snow
        Switching        ///< asphalt -> gravel -> dirt -> snow around the loop
    };

    /// \brief What the ground away from the road is.
    enum class GroundStyle
    {
        Plain,     ///< the flat world's ground material
        Urban,     ///< lawns with worn patches
        Mountain,  ///< scree, dirt and alpine grass
        Meadow,    ///< short grass with dirt patches
        Snow,      ///< snow with wind-blown bare patches
        Mixed      ///< meadow, snow in the snow zone of the switching road
    };

    /// \brief The parameters of a scenario.
    struct Recipe
    {
        TerrainStyle terrain = TerrainStyle::Flat;
        RoadStyle road = RoadStyle::Plain;
        GroundStyle ground = GroundStyle::Plain;
        SurfaceClass plain_ground = SurfaceClass::Asphalt;  ///< Plain styles only
        bool winter = false;                                ///< brown vegetation, snow caps on objects
        double plain_height = 0.0;                          ///< Flat terrain only [m]
        double half_width = 2.5;                            ///< traversable corridor each side of the centreline [m]
        double shoulder = 1.0;                              ///< shoulder / sidewalk width beyond it [m]
        double blend = 5.0;                 ///< width over which the road cross-section blends into the terrain [m]
        double route_radius = 62.0;         ///< mean radius of the loop [m]
        double route_wobble = 0.18;         ///< relative radial variation of the loop's waypoints
        double min_route_radius = 20.0;     ///< [m]
        double tall_grass_threshold = 2.0;  ///< fbm level above which tall grass grows (> 1: none)
        double tall_grass_min = 0.6;        ///< [m]
        double tall_grass_max = 1.2;        ///< [m]
    };

    /// \brief The road's influence on a place: distance and offset from the nearest centreline point.
    struct RoadSample
    {
        double distance = std::numeric_limits<double>::infinity();  ///< to the centreline [m]
        double lateral = 0.0;  ///< signed offset, left of the direction of travel positive [m]
        double z = 0.0;        ///< the road profile's height there [m]
        double s = 0.0;        ///< arc length of the nearest centreline point [m]
    };

    /// \brief Grids of the road's influence (distance saturates at `influence`).
    struct RoadFields
    {
        NodeGrid distance;
        NodeGrid lateral;
        NodeGrid z;
        NodeGrid s;
        double influence = 12.0;  ///< [m]
    };

    /// \brief A blob-shaped region of one material (a pond, a mud pit, a parking lot...): the points whose
    /// normalised radius |p - centre| / radius * (1 + edge_noise * noise) is below 1.
    struct Patch
    {
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        double radius = 1.0;  ///< [m]
        double edge_noise = 0.25;
        SurfaceClass surface = SurfaceClass::Water;
        bool on_road = false;  ///< may lie on the road (shallow mud puddles)
        /// \brief The flat surface's height [m], or NaN when the terrain is kept.
        double level = std::numeric_limits<double>::quiet_NaN();
        float look = 0.5f;  ///< colour variant in [0, 1]
        std::uint64_t seed = 0;

        double normalisedRadius(double x, double y) const;
        /// \brief The largest distance from the centre [m] at which normalisedRadius() can be <= `level`.
        double reach(double level) const
        {
            return level * radius / (1.0 - edge_noise);
        }
        bool contains(double x, double y) const
        {
            return normalisedRadius(x, y) < 1.0;
        }
    };

    /// \brief An object with what the ray casting and the ground truth need precomputed.
    struct Primitive
    {
        WorldObject object;
        double cos_yaw = 1.0;
        double sin_yaw = 0.0;
        double ground_z = 0.0;   ///< ground height under the centre [m]
        bool obstructs = false;  ///< non-traversable class with a part below the clearance height
        Eigen::Vector2d footprint_half = Eigen::Vector2d::Zero();  ///< local x / y half sizes (or radii) [m]
        double top_z = 0.0;                                        ///< highest point [m]
        Eigen::Vector4d aabb = Eigen::Vector4d::Zero();            ///< min x, min y, max x, max y incl. footprint [m]
    };

    /// \brief A uniform grid over the xy plane listing the primitives overlapping each cell.
    struct ObjectGrid
    {
        double x0 = 0.0;
        double y0 = 0.0;
        double cell = 4.0;
        int nx = 0;
        int ny = 0;
        std::vector<std::uint32_t> offsets;  ///< cell k's items are items[offsets[k] .. offsets[k + 1])
        std::vector<std::uint32_t> items;
        std::vector<float> max_top;  ///< highest primitive top per cell [m] (-inf when empty)
    };

    /// \brief Everything a World is.
    struct WorldData
    {
        Scenario scenario = Scenario::OffroadSummer;
        unsigned seed = 0;
        std::uint64_t noise_seed = 0;
        Recipe recipe;
        WorldBounds bounds;
        NodeGrid height;  ///< ground (water surface over ponds) [m]
        NodeGrid top;     ///< ground + vegetation [m]
        double min_height = 0.0;
        double max_top = 0.0;  ///< of the terrain and vegetation [m]
        RoadFields road;
        Route route;
        std::vector<Patch> patches;  ///< in priority order: the first containing a point decides
        std::vector<WorldObject> objects;
        std::vector<Primitive> primitives;
        ObjectGrid object_grid;
        double max_object_top = -std::numeric_limits<double>::infinity();
        Lighting lighting;

        RoadSample roadAt(double x, double y) const;
        /// \brief The first patch containing (x, y) that is allowed there, or nullptr.
        const Patch *patchAt(double x, double y, bool on_road) const;
    };

    /// \brief Samples per metre of route (the centreline spacing is 1 / this).
    constexpr double kRouteSamplesPerMetre = 2.0;
}  // namespace trav::sim::detail
