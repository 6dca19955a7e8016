#include "Materials.h"

#include "Units.h"
#include "Noise.h"

#include <cmath>

namespace trav::sim::detail
{
    namespace
    {
        constexpr double kRutHalfWidth = 0.3;
        constexpr double kGrassStripHalfWidth = 0.35;

        using Colour = Eigen::Vector3f;

        /// How a material looks: two colours mixed by a patch noise, mottling and grain.
        struct Look
        {
            Colour base;
            Colour alternate;
            double patch_scale;  ///< [m]
            double mottle;       ///< relative amplitude of 0.6 m mottling
            double grain;        ///< relative amplitude of 2 cm grain
        };

        Look summerLook(SurfaceClass surface)
        {
            switch (surface)
            {
            case SurfaceClass::Asphalt:
                return {{0.055f, 0.055f, 0.060f}, {0.095f, 0.093f, 0.090f}, 4.0, 0.15, 0.30};
            case SurfaceClass::Concrete:
                return {{0.30f, 0.29f, 0.27f}, {0.22f, 0.22f, 0.21f}, 3.0, 0.10, 0.15};
            case SurfaceClass::Gravel:
                return {{0.24f, 0.21f, 0.18f}, {0.33f, 0.31f, 0.28f}, 2.5, 0.15, 0.45};
            case SurfaceClass::Dirt:
                return {{0.20f, 0.13f, 0.08f}, {0.28f, 0.20f, 0.13f}, 3.0, 0.15, 0.20};
            case SurfaceClass::ShortGrass:
                return {{0.07f, 0.16f, 0.03f}, {0.15f, 0.20f, 0.06f}, 4.0, 0.20, 0.35};
            case SurfaceClass::ShallowMud:
                return {{0.13f, 0.09f, 0.055f}, {0.17f, 0.12f, 0.075f}, 1.5, 0.10, 0.10};
            case SurfaceClass::Snow:
                return {{0.80f, 0.82f, 0.86f}, {0.70f, 0.72f, 0.77f}, 5.0, 0.05, 0.05};
            case SurfaceClass::TallGrass:
                return {{0.09f, 0.17f, 0.04f}, {0.17f, 0.21f, 0.07f}, 3.0, 0.25, 0.40};
            case SurfaceClass::DeepMud:
                return {{0.12f, 0.085f, 0.05f}, {0.16f, 0.115f, 0.07f}, 1.5, 0.08, 0.08};
            case SurfaceClass::Water:
                return {{0.02f, 0.03f, 0.035f}, {0.03f, 0.04f, 0.045f}, 5.0, 0.05, 0.02};
            case SurfaceClass::Ice:
                return {{0.50f, 0.55f, 0.60f}, {0.64f, 0.67f, 0.71f}, 3.0, 0.10, 0.05};
            case SurfaceClass::DeepSnow:
                return {{0.80f, 0.83f, 0.88f}, {0.72f, 0.75f, 0.80f}, 5.0, 0.04, 0.04};
            case SurfaceClass::Kerb:
                return {{0.32f, 0.31f, 0.29f}, {0.26f, 0.26f, 0.25f}, 1.0, 0.10, 0.15};
            case SurfaceClass::Bump:
                return {{0.20f, 0.13f, 0.08f}, {0.28f, 0.20f, 0.13f}, 3.0, 0.15, 0.20};
            case SurfaceClass::TreeTrunk:
                return {{0.12f, 0.08f, 0.05f}, {0.17f, 0.12f, 0.08f}, 0.5, 0.20, 0.30};
            case SurfaceClass::TreeCanopy:
                return {{0.05f, 0.13f, 0.03f}, {0.11f, 0.19f, 0.05f}, 1.5, 0.30, 0.45};
            case SurfaceClass::Bush:
                return {{0.08f, 0.15f, 0.04f}, {0.14f, 0.19f, 0.06f}, 1.0, 0.30, 0.45};
            case SurfaceClass::Rock:
                return {{0.20f, 0.19f, 0.18f}, {0.27f, 0.26f, 0.24f}, 0.8, 0.20, 0.25};
            case SurfaceClass::Fence:
                return {{0.25f, 0.17f, 0.10f}, {0.30f, 0.22f, 0.14f}, 0.5, 0.15, 0.20};
            case SurfaceClass::Building:
                return {{0.35f, 0.33f, 0.30f}, {0.30f, 0.12f, 0.07f}, 6.0, 0.08, 0.10};
            case SurfaceClass::Wall:
                return {{0.28f, 0.27f, 0.25f}, {0.22f, 0.20f, 0.17f}, 2.0, 0.10, 0.15};
            }
            return {{0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f}, 1.0, 0.0, 0.0};
        }

        /// Winter: brown, dry vegetation; frozen ground.
        Look lookOf(SurfaceClass surface, bool wintry)
        {
            Look look = summerLook(surface);
            if (!wintry)
                return look;
            switch (surface)
            {
            case SurfaceClass::TallGrass:
                return {{0.30f, 0.22f, 0.12f}, {0.40f, 0.32f, 0.18f}, 3.0, 0.25, 0.40};
            case SurfaceClass::ShortGrass:
                return {{0.22f, 0.18f, 0.10f}, {0.28f, 0.24f, 0.14f}, 4.0, 0.20, 0.35};
            case SurfaceClass::Bush:
                return {{0.20f, 0.14f, 0.08f}, {0.27f, 0.19f, 0.11f}, 1.0, 0.30, 0.45};
            case SurfaceClass::Dirt:
                return {{0.17f, 0.12f, 0.08f}, {0.24f, 0.18f, 0.12f}, 3.0, 0.15, 0.20};
            default:
                return look;
            }
        }

        Colour mix(const Colour &a, const Colour &b, double t)
        {
            return a + static_cast<float>(std::clamp(t, 0.0, 1.0)) * (b - a);
        }

        Colour texturedColour(const WorldData &world, SurfaceClass surface, const Look &look, double x, double y)
        {
            const int id = static_cast<int>(surface);
            const double patch =
                0.5 + 0.8 * fbm(noiseSeed(world, NoiseStream::ColourPatches, id), x, y, look.patch_scale, 3);
            const double mottle = fbm(noiseSeed(world, NoiseStream::ColourMottle, id), x, y, 0.6, 2);
            const std::uint64_t grain_hash =
                hash3(noiseSeed(world, NoiseStream::ColourGrain, id), static_cast<std::int64_t>(std::floor(x * 50.0)),
                      static_cast<std::int64_t>(std::floor(y * 50.0)));
            const double grain = 2.0 * unitFromHash(grain_hash) - 1.0;
            const double factor = (1.0 + look.mottle * mottle) * (1.0 + look.grain * grain);
            return (mix(look.base, look.alternate, patch) * static_cast<float>(factor)).cwiseMax(0.0f).cwiseMin(1.0f);
        }

        SurfaceClass switchingSurface(int zone)
        {
            constexpr SurfaceClass kZones[] = {SurfaceClass::Asphalt, SurfaceClass::Gravel, SurfaceClass::Dirt,
                                               SurfaceClass::Snow};
            return kZones[zone];
        }

        bool inRut(double lateral)
        {
            return std::abs(std::abs(lateral) - kRutOffset) < kRutHalfWidth;
        }

        SurfaceClass dirtTrackSurface(const WorldData &world, const RoadSample &road, double x, double y)
        {
            if (const Patch *puddle = world.patchAt(x, y, true); puddle != nullptr)
                return puddle->surface;
            return std::abs(road.lateral) < kGrassStripHalfWidth ? SurfaceClass::ShortGrass : SurfaceClass::Dirt;
        }

        /// A place and its zone of the switching road (-1 where the world has no zones), computed once.
        struct Place
        {
            double x;
            double y;
            int zone;
        };

        Place placeAt(const WorldData &world, double x, double y)
        {
            const bool zoned = world.recipe.road == RoadStyle::Switching || world.recipe.ground == GroundStyle::Mixed;
            return {x, y, zoned ? switchZoneAt(world, x, y) : -1};
        }

        SurfaceClass roadSurface(const WorldData &world, const RoadSample &road, const Place &place)
        {
            switch (world.recipe.road)
            {
            case RoadStyle::Plain:
                return world.recipe.plain_ground;
            case RoadStyle::Asphalt:
                return SurfaceClass::Asphalt;
            case RoadStyle::MountainGravel:
                return fbm(noiseSeed(world, NoiseStream::RoadPatches), place.x, place.y, 4.0, 3) > 0.3
                           ? SurfaceClass::Dirt
                           : SurfaceClass::Gravel;
            case RoadStyle::DirtTrack:
                return dirtTrackSurface(world, road, place.x, place.y);
            case RoadStyle::SnowTrack:
                return SurfaceClass::Snow;
            case RoadStyle::Switching:
                return place.zone == 2 ? dirtTrackSurface(world, road, place.x, place.y) : switchingSurface(place.zone);
            }
            return SurfaceClass::Dirt;
        }

        SurfaceClass shoulderSurface(const WorldData &world, const Place &place)
        {
            switch (world.recipe.road)
            {
            case RoadStyle::Plain:
                return world.recipe.plain_ground;
            case RoadStyle::Asphalt:
                return SurfaceClass::Concrete;
            case RoadStyle::MountainGravel:
                return SurfaceClass::Gravel;
            case RoadStyle::DirtTrack:
                return SurfaceClass::ShortGrass;
            case RoadStyle::SnowTrack:
                return SurfaceClass::Snow;
            case RoadStyle::Switching:
                return place.zone == 1   ? SurfaceClass::Gravel
                       : place.zone == 3 ? SurfaceClass::Snow
                                         : SurfaceClass::ShortGrass;
            }
            return SurfaceClass::ShortGrass;
        }

        double tallGrassField(const WorldData &world, double x, double y)
        {
            return fbm(noiseSeed(world, NoiseStream::TallGrass), x, y, 9.0, 3);
        }

        double tallGrassThresholdAt(const WorldData &world, const Place &place)
        {
            const bool snow_zone = world.recipe.ground == GroundStyle::Mixed && place.zone == 3;
            return world.recipe.tall_grass_threshold + (snow_zone ? 0.12 : 0.0);
        }

        SurfaceClass meadowSurface(const WorldData &world, double x, double y)
        {
            if (fbm(noiseSeed(world, NoiseStream::DirtPatches), x, y, 6.0, 3) > 0.42)
                return SurfaceClass::Dirt;
            if (fbm(noiseSeed(world, NoiseStream::GravelPatches), x, y, 8.0, 2) > 0.55)
                return SurfaceClass::Gravel;
            return SurfaceClass::ShortGrass;
        }

        /// Snow, with wind-blown bare patches of frozen dirt and of dry short grass (brown, like dry tall grass).
        SurfaceClass snowSurface(const WorldData &world, double x, double y)
        {
            if (fbm(noiseSeed(world, NoiseStream::DirtPatches), x, y, 6.0, 3) > 0.5)
                return SurfaceClass::Dirt;
            if (fbm(noiseSeed(world, NoiseStream::GravelPatches), x, y, 7.0, 3) > 0.33)
                return SurfaceClass::ShortGrass;
            return SurfaceClass::Snow;
        }

        SurfaceClass backgroundSurface(const WorldData &world, const Place &place)
        {
            const double x = place.x;
            const double y = place.y;
            switch (world.recipe.ground)
            {
            case GroundStyle::Plain:
                return world.recipe.plain_ground;
            case GroundStyle::Urban:
                return fbm(noiseSeed(world, NoiseStream::DirtPatches), x, y, 5.0, 3) > 0.5 ? SurfaceClass::Dirt
                                                                                           : SurfaceClass::ShortGrass;
            case GroundStyle::Mountain:
            {
                const double scree = fbm(noiseSeed(world, NoiseStream::GravelPatches), x, y, 7.0, 3);
                return scree > 0.2     ? SurfaceClass::Gravel
                       : scree < -0.15 ? SurfaceClass::Dirt
                                       : SurfaceClass::ShortGrass;
            }
            case GroundStyle::Meadow:
                return meadowSurface(world, x, y);
            case GroundStyle::Snow:
                return snowSurface(world, x, y);
            case GroundStyle::Mixed:
                return place.zone == 3 ? snowSurface(world, x, y) : meadowSurface(world, x, y);
            }
            return SurfaceClass::ShortGrass;
        }

        Colour roadMarkings(const WorldData &world, const Colour &colour, double x, double y)
        {
            const RoadSample road = world.roadAt(x, y);
            const double half = world.recipe.half_width;
            const bool centre_dash = std::abs(road.lateral) < 0.06 && std::fmod(road.s, 9.0) < 3.0;
            const bool edge_line = std::abs(road.lateral) > half - 0.32 && std::abs(road.lateral) < half - 0.2;
            if (road.distance > half || !(centre_dash || edge_line))
                return colour;
            return Colour(0.62f, 0.62f, 0.58f);
        }

        Colour trackWear(const WorldData &world, SurfaceClass surface, const Colour &colour, double x, double y)
        {
            const RoadSample road = world.roadAt(x, y);
            if (road.distance > world.recipe.half_width || !inRut(road.lateral))
                return colour;
            if (surface == SurfaceClass::Snow)
                return mix(colour, Colour(0.45f, 0.40f, 0.35f), 0.3);
            return colour * 0.85f;
        }

        /// Snow caught in dry grass, mostly near its top.
        Colour snowDusted(const WorldData &world, const Colour &colour, double x, double y, double depth)
        {
            const double dust = 0.5 + 0.5 * fbm(noiseSeed(world, NoiseStream::SnowCaps), x, y, 0.8, 2);
            return mix(colour, Colour(0.78f, 0.80f, 0.85f), (0.3 + 0.5 * dust) * std::max(0.0, 1.0 - 1.5 * depth));
        }

        Colour waterColour(const WorldData &world, const Colour &colour, double x, double y)
        {
            const Patch *pond = world.patchAt(x, y, false);
            if (pond == nullptr || pond->look < 0.5f)
                return colour;
            return Colour(0.12f, 0.095f, 0.065f);  // shallow-looking, muddy
        }
    }  // namespace

    std::uint64_t noiseSeed(const WorldData &world, NoiseStream stream, int offset)
    {
        return streamSeed(world.noise_seed, static_cast<std::uint64_t>(stream) + static_cast<std::uint64_t>(offset));
    }

    int switchZoneAt(const WorldData &world, double x, double y)
    {
        const double angle = std::atan2(y, x);
        const double ragged = 0.012 * fbm(noiseSeed(world, NoiseStream::ZoneEdge), x, y, 3.0, 2);
        const double fraction = (angle + kPi) / (2.0 * kPi) + ragged;
        const int zone = static_cast<int>(std::floor(fraction * 4.0));
        return ((zone % 4) + 4) % 4;
    }

    bool wintryAt(const WorldData &world, double x, double y)
    {
        return world.recipe.winter || (world.recipe.ground == GroundStyle::Mixed && switchZoneAt(world, x, y) == 3);
    }

    SurfaceClass groundMaterial(const WorldData &world, double x, double y)
    {
        if (world.recipe.ground == GroundStyle::Plain)
            return world.recipe.plain_ground;
        const RoadSample road = world.roadAt(x, y);
        const Place place = placeAt(world, x, y);
        if (road.distance <= world.recipe.half_width)
            return roadSurface(world, road, place);
        if (road.distance <= world.recipe.half_width + world.recipe.shoulder)
            return shoulderSurface(world, place);
        if (const Patch *patch = world.patchAt(x, y, false); patch != nullptr)
            return patch->surface;
        if (tallGrassField(world, x, y) > tallGrassThresholdAt(world, place))
            return SurfaceClass::TallGrass;
        return backgroundSurface(world, place);
    }

    double vegetationHeight(const WorldData &world, SurfaceClass surface, double x, double y)
    {
        if (surface == SurfaceClass::TallGrass)
        {
            const Recipe &recipe = world.recipe;
            const double variation = 0.5 + 0.5 * fbm(noiseSeed(world, NoiseStream::TallGrassHeight), x, y, 3.0, 2);
            const double full = recipe.tall_grass_min + (recipe.tall_grass_max - recipe.tall_grass_min) * variation;
            const double threshold = tallGrassThresholdAt(world, placeAt(world, x, y));
            const double edge = smoothstep(threshold, threshold + 0.08, tallGrassField(world, x, y));
            return full * (0.6 + 0.4 * edge);
        }
        if (surface == SurfaceClass::ShortGrass)
            return 0.04 + 0.04 * (0.5 + 0.5 * fbm(noiseSeed(world, NoiseStream::ShortGrassHeight), x, y, 1.5, 2));
        return 0.0;
    }

    double vegetationDensity(SurfaceClass surface)
    {
        return surface == SurfaceClass::TallGrass ? 2.2 : 40.0;
    }

    Eigen::Vector3f groundAlbedo(const WorldData &world, SurfaceClass surface, double x, double y,
                                 double vegetation_depth)
    {
        Colour colour = texturedColour(world, surface, lookOf(surface, wintryAt(world, x, y)), x, y);
        if (surface == SurfaceClass::Asphalt && world.recipe.road == RoadStyle::Asphalt)
            colour = roadMarkings(world, colour, x, y);
        if (surface == SurfaceClass::Dirt || surface == SurfaceClass::Snow)
            colour = trackWear(world, surface, colour, x, y);
        if (surface == SurfaceClass::Water)
            colour = waterColour(world, colour, x, y);
        if (surface == SurfaceClass::TallGrass && wintryAt(world, x, y))
            colour = snowDusted(world, colour, x, y, vegetation_depth);
        if (vegetation_depth > 0.0)
            colour *= static_cast<float>(std::max(0.35, 1.0 - 0.6 * vegetation_depth));
        return colour;
    }

    Eigen::Vector3f objectAlbedo(const WorldData &world, const Primitive &primitive, const Eigen::Vector3d &point,
                                 const Eigen::Vector3d &normal)
    {
        const WorldObject &object = primitive.object;
        const double x = point.x() + 0.7 * point.z();
        const double y = point.y() - 0.4 * point.z();
        if (object.surface == SurfaceClass::Bump)
            return groundAlbedo(world, groundMaterial(world, point.x(), point.y()), point.x(), point.y(), 0.0) * 0.95f;
        const bool wintry = wintryAt(world, point.x(), point.y());
        Look look = lookOf(object.surface, wintry);
        if (object.surface == SurfaceClass::Rock && object.tint > 0.6f)
            look = lookOf(SurfaceClass::Gravel, wintry);
        if (object.surface == SurfaceClass::TreeCanopy && wintry)
            look = object.tint > 0.5f ? Look{{0.03f, 0.07f, 0.03f}, {0.05f, 0.10f, 0.04f}, 1.5, 0.3, 0.45}
                                      : Look{{0.16f, 0.12f, 0.09f}, {0.22f, 0.17f, 0.12f}, 1.5, 0.3, 0.45};
        look.base = mix(look.base, look.alternate, object.tint);
        Colour colour = texturedColour(world, object.surface, look, x, y);
        if (wintry && normal.z() > 0.45)
        {
            const double caps = 0.5 + 0.5 * fbm(noiseSeed(world, NoiseStream::SnowCaps), x, y, 0.7, 2);
            colour = mix(colour, Colour(0.78f, 0.80f, 0.85f), smoothstep(0.45, 0.85, normal.z()) * (0.4 + 0.6 * caps));
        }
        return colour;
    }
}  // namespace trav::sim::detail
