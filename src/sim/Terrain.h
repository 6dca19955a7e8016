#pragma once
/// \file
/// \brief Building the terrain of a world (private): the natural heightfield, the road profile, the road's
/// influence fields, the final height grid (road cut and fill, flattened ponds) and the vegetation top.

#include "Noise.h"
#include "WorldData.h"

#include <vector>

namespace trav::sim::detail
{
    /// \brief A Gaussian mound (a steep knoll or embankment).
    struct Knoll
    {
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        double sigma = 5.0;   ///< [m]
        double height = 4.0;  ///< [m]
    };

    /// \brief The natural terrain before the road is cut into it.
    struct NaturalTerrain
    {
        TerrainStyle style = TerrainStyle::Flat;
        double plain_height = 0.0;
        std::uint64_t seed = 0;
        std::vector<Knoll> knolls;

        /// \brief Height [m] at (x, y).
        double heightAt(double x, double y) const;
    };

    /// \brief The natural terrain of `recipe`, with knolls placed by `random` away from the route.
    NaturalTerrain makeNaturalTerrain(const Recipe &recipe, std::uint64_t seed, const Route &route, Random &random);

    /// \brief The road's height at each route point: the natural height smoothed along the loop (a
    /// circular moving average) so that the grade stays moderate.
    std::vector<double> roadProfile(const NaturalTerrain &terrain, const Route &route, double window);

    /// \brief Grids of distance, signed offset, profile height and arc length of the nearest centreline
    /// point, on the nodes of `like`, within `influence` of the route.
    RoadFields makeRoadFields(const Route &route, const std::vector<double> &profile, const NodeGrid &like,
                              double influence);

    /// \brief The road's cross-section height at a place near it [m] (profile, crown, ruts, sidewalks).
    double roadCrossSection(const Recipe &recipe, const RoadSample &road);

    /// \brief The ground height grid: the road's cross-section blended into the natural terrain beyond the
    /// shoulder, patches with a level flattened (ponds, mud pits).
    NodeGrid makeHeightGrid(const WorldData &world, const NaturalTerrain &terrain);

    /// \brief The vegetation top grid: height + vegetationHeight(materialAt) at every node.
    NodeGrid makeTopGrid(const WorldData &world);
}  // namespace trav::sim::detail
