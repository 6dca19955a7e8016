#pragma once
/// \file
/// \brief What a ray of the simulator hits: a ground material or an object class, and whether that class
/// is traversable.

#include <cstdint>

namespace trav::sim
{
    /// \brief The surface classes of the simulated world: ground materials first, then objects.
    ///
    /// Traversable: asphalt, concrete, gravel, dirt, short grass, shallow mud, (shallow) snow, kerbs and low
    /// bumps (both < 10 cm). Non-traversable without geometry: water, ice, deep mud, deep snow (flat, and
    /// coloured like their traversable relatives). Non-traversable that looks traversable: tall grass (the
    /// colour family of short grass, 0.6-1.2 m, partly transparent to LiDAR). Geometric obstacles: trees,
    /// bushes, rocks, fences, buildings, walls. Steep slopes are non-traversable whatever their material
    /// (World::groundTruthAt()).
    enum class SurfaceClass : std::uint8_t
    {
        Asphalt,
        Concrete,
        Gravel,
        Dirt,
        ShortGrass,
        ShallowMud,
        Snow,
        TallGrass,
        DeepMud,
        Water,
        Ice,
        DeepSnow,
        Kerb,
        Bump,
        TreeTrunk,
        TreeCanopy,
        Bush,
        Rock,
        Fence,
        Building,
        Wall
    };

    /// \brief The number of surface classes.
    constexpr int kSurfaceClassCount = static_cast<int>(SurfaceClass::Wall) + 1;

    /// \brief A lower-case name, e.g. "short-grass".
    const char *toString(SurfaceClass surface);

    /// \brief Whether a vehicle may drive over this class (a steep slope is non-traversable anyway).
    bool isTraversableClass(SurfaceClass surface);

    /// \brief Whether the class is an object (placed on the ground) rather than a ground material.
    bool isObjectClass(SurfaceClass surface);

    /// \brief The LiDAR reflectivity of the class, in [0, 1] (the intensity of a perpendicular return).
    double lidarReflectivity(SurfaceClass surface);
}  // namespace trav::sim
