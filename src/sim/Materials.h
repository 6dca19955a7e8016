#pragma once
/// \file
/// \brief Surface materials of the ground, vegetation heights, and the albedo (colour + texture) of every
/// surface (private).

#include "WorldData.h"

#include <Eigen/Core>

namespace trav::sim::detail
{
    /// \brief Named noise streams of a world (seeds are streamSeed(noise_seed, stream)).
    enum class NoiseStream : std::uint64_t
    {
        TerrainLarge = 1,
        TerrainMid,
        TerrainFine,
        TallGrass,
        TallGrassHeight,
        ShortGrassHeight,
        DirtPatches,
        GravelPatches,
        RoadPatches,
        ZoneEdge,
        PatchEdges,
        Forest,
        ColourPatches = 100,  ///< + the surface class
        ColourMottle = 200,
        ColourGrain = 300,
        SnowCaps = 400
    };

    /// \brief The seed of a noise stream of `world`.
    std::uint64_t noiseSeed(const WorldData &world, NoiseStream stream, int offset = 0);

    /// \brief The zone of the switching road at (x, y): 0 asphalt, 1 gravel, 2 dirt, 3 snow (by the polar
    /// angle around the world's centre, with a ragged edge).
    int switchZoneAt(const WorldData &world, double x, double y);

    /// \brief Whether (x, y) looks wintry (snow caps, brown vegetation).
    bool wintryAt(const WorldData &world, double x, double y);

    /// \brief The ground material at (x, y): road, shoulder, patches, tall grass, background, in that order.
    SurfaceClass groundMaterial(const WorldData &world, double x, double y);

    /// \brief The vegetation height [m] at (x, y) of ground material `surface`: tall grass 0.6-1.2 m
    /// (recipe), short grass 4-8 cm, 0 for everything else.
    double vegetationHeight(const WorldData &world, SurfaceClass surface, double x, double y);

    /// \brief Optical density of the vegetation of `surface` [1/m] (mean free path = 1 / density).
    double vegetationDensity(SurfaceClass surface);

    /// \brief Albedo (linear RGB) of the ground material `surface` at (x, y); `vegetation_depth` [m] below the
    /// vegetation top darkens it.
    Eigen::Vector3f groundAlbedo(const WorldData &world, SurfaceClass surface, double x, double y,
                                 double vegetation_depth);

    /// \brief Albedo (linear RGB) of an object at a point of its surface with that normal.
    Eigen::Vector3f objectAlbedo(const WorldData &world, const Primitive &primitive, const Eigen::Vector3d &point,
                                 const Eigen::Vector3d &normal);
}  // namespace trav::sim::detail
