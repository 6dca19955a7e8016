#pragma once
/// \file
/// \brief Placing patches (ponds, mud, snow drifts, lots) and objects (trees, bushes, rocks, bumps, fences,
/// buildings, walls, kerbs) in a world (private).

#include "Noise.h"
#include "Terrain.h"
#include "WorldData.h"

#include <vector>

namespace trav::sim::detail
{
    /// \brief The patches of the world's scenario, in priority order, placed beside the route (only shallow
    /// mud puddles may lie on it). Needs the world's route, recipe and road fields.
    std::vector<Patch> placePatches(const WorldData &world, const NaturalTerrain &terrain, Random &random);

    /// \brief The objects of the world's scenario, none obstructing within the route's corridor. Needs
    /// everything but the objects and the top grid.
    std::vector<WorldObject> placeObjects(const WorldData &world, Random &random);
}  // namespace trav::sim::detail
