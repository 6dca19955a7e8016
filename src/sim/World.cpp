#include "trav/sim/World.h"

#include "Materials.h"
#include "Noise.h"
#include "Objects.h"
#include "Placement.h"
#include "Raycast.h"
#include "Recipes.h"
#include "RouteBuilder.h"
#include "Terrain.h"
#include "WorldData.h"

#include "trav/core/Error.h"

#include <cmath>

namespace trav::sim
{
    namespace
    {
        constexpr double kWorldHalfSize = 120.0;    ///< [m]
        constexpr double kGridResolution = 0.25;    ///< terrain nodes [m]
        constexpr double kObjectCell = 4.0;         ///< object grid cells [m]
        constexpr double kSlopeHalfBaseline = 0.5;  ///< [m]

        detail::NodeGrid blankGrid(const WorldBounds &bounds, float fill)
        {
            const int nx = static_cast<int>(std::lround((bounds.max_x - bounds.min_x) / kGridResolution)) + 1;
            const int ny = static_cast<int>(std::lround((bounds.max_y - bounds.min_y) / kGridResolution)) + 1;
            return detail::NodeGrid(bounds.min_x, bounds.min_y, kGridResolution, nx, ny, fill);
        }

        /// Top grid, primitives, object grid and extremes, once height, patches and objects are set.
        void finishWorld(detail::WorldData &world)
        {
            world.top = detail::makeTopGrid(world);
            const auto &heights = world.height.values();
            const auto &tops = world.top.values();
            world.min_height = *std::min_element(heights.begin(), heights.end());
            world.max_top = *std::max_element(tops.begin(), tops.end());
            world.primitives.clear();
            for (const WorldObject &object : world.objects)
            {
                const detail::Primitive primitive =
                    detail::makePrimitive(object, world.height.sample(object.centre.x(), object.centre.y()));
                world.max_object_top = std::max(world.max_object_top, primitive.top_z);
                world.primitives.push_back(primitive);
            }
            world.object_grid = detail::makeObjectGrid(world.primitives, world.bounds, kObjectCell);
        }

        std::string objectProblem(const WorldObject &object, std::size_t index)
        {
            const std::string where = "objects[" + std::to_string(index) + "]";
            if (!object.centre.allFinite() || !std::isfinite(object.yaw))
                return where + ": centre and yaw must be finite";
            if (!object.half_extents.allFinite() || (object.half_extents.array() <= 0.0).any())
                return where + ": half_extents must be finite and > 0";
            if (!isObjectClass(object.surface))
                return where + ": surface must be an object class, got " + toString(object.surface);
            return "";
        }
    }  // namespace

    std::string FlatWorldSpec::validate() const
    {
        if (!std::isfinite(half_size) || half_size <= 0.0 || half_size > 1000.0)
            return "half_size: must lie in (0, 1000] m, got " + std::to_string(half_size);
        if (!std::isfinite(height))
            return "height: must be finite";
        if (isObjectClass(ground))
            return std::string("ground: must be a ground material, got ") + toString(ground);
        if (!std::isfinite(route_radius) || route_radius <= 0.0 || route_radius >= half_size)
            return "route_radius: must lie in (0, half_size), got " + std::to_string(route_radius);
        if (!std::isfinite(route_half_width) || route_half_width <= 0.0)
            return "route_half_width: must be > 0, got " + std::to_string(route_half_width);
        for (std::size_t i = 0; i < objects.size(); ++i)
            if (std::string problem = objectProblem(objects[i], i); !problem.empty())
                return problem;
        return "";
    }

    World::World(std::shared_ptr<const detail::WorldData> data)
      : data_(std::move(data)), lighting_(data_->lighting)
    {
    }

    const WorldBounds &World::bounds() const
    {
        return data_->bounds;
    }
    Scenario World::scenario() const
    {
        return data_->scenario;
    }
    unsigned World::seed() const
    {
        return data_->seed;
    }
    const Route &World::route() const
    {
        return data_->route;
    }
    const Lighting &World::lighting() const
    {
        return lighting_;
    }
    World World::withLighting(const Lighting &lighting) const
    {
        World world = *this;
        world.lighting_ = lighting;
        return world;
    }
    const std::vector<WorldObject> &World::objects() const
    {
        return data_->objects;
    }

    double World::heightAt(double x, double y) const
    {
        return data_->height.sample(x, y);
    }

    double World::vegetationHeightAt(double x, double y) const
    {
        return std::max(0.0, data_->top.sample(x, y) - data_->height.sample(x, y));
    }

    SurfaceClass World::materialAt(double x, double y) const
    {
        return detail::groundMaterial(*data_, x, y);
    }

    Eigen::Vector3d World::normalAt(double x, double y) const
    {
        return detail::groundNormal(*data_, x, y, kSlopeHalfBaseline);
    }

    double World::slopeAt(double x, double y) const
    {
        return std::acos(std::clamp(normalAt(x, y).z(), -1.0, 1.0));
    }

    GroundTruth World::groundTruthAt(double x, double y) const
    {
        const detail::WorldData &world = *data_;
        if (!world.bounds.contains(x, y))
            return GroundTruth::Unknown;
        const int cell = detail::objectCellOf(world.object_grid, x, y);
        if (cell >= 0)
        {
            const auto &grid = world.object_grid;
            for (std::uint32_t k = grid.offsets[static_cast<std::size_t>(cell)];
                 k < grid.offsets[static_cast<std::size_t>(cell) + 1]; ++k)
                if (detail::inFootprint(world.primitives[grid.items[k]], x, y))
                    return GroundTruth::NonTraversable;
        }
        if (!isTraversableClass(materialAt(x, y)) || slopeAt(x, y) > kMaxTraversableSlope)
            return GroundTruth::NonTraversable;
        return GroundTruth::Traversable;
    }

    bool World::isTraversable(double x, double y) const
    {
        return groundTruthAt(x, y) == GroundTruth::Traversable;
    }

    std::optional<RayHit> World::raycast(const Eigen::Vector3d &origin, const Eigen::Vector3d &direction,
                                         double max_range, const RaycastOptions &options) const
    {
        const double norm = direction.norm();
        if (!(norm > 0.0) || !std::isfinite(norm) || !origin.allFinite() || !(max_range > 0.0))
            return std::nullopt;
        return detail::castRay(*data_, origin, direction / norm, max_range, options);
    }

    World makeWorld(Scenario scenario, unsigned seed)
    {
        auto world = std::make_shared<detail::WorldData>();
        world->scenario = scenario;
        world->seed = seed;
        world->noise_seed = detail::streamSeed(seed, 1000u + static_cast<std::uint64_t>(scenario));
        world->recipe = detail::recipeFor(scenario);
        world->lighting = detail::lightingFor(scenario);
        world->bounds = WorldBounds{-kWorldHalfSize, -kWorldHalfSize, kWorldHalfSize, kWorldHalfSize};
        const detail::Recipe &recipe = world->recipe;
        detail::Random random(detail::streamSeed(world->noise_seed, 1));
        world->route = detail::makeLoopRoute(random, recipe.route_radius, recipe.route_wobble, recipe.min_route_radius,
                                             recipe.half_width);
        const detail::NaturalTerrain terrain =
            detail::makeNaturalTerrain(recipe, detail::streamSeed(world->noise_seed, 2), world->route, random);
        const double window = recipe.terrain == detail::TerrainStyle::Mountain ? 30.0 : 20.0;
        const double influence = recipe.half_width + recipe.shoulder + recipe.blend + 2.0;
        world->road = detail::makeRoadFields(world->route, detail::roadProfile(terrain, world->route, window),
                                             blankGrid(world->bounds, 0.0f), influence);
        world->patches = detail::placePatches(*world, terrain, random);
        world->height = detail::makeHeightGrid(*world, terrain);
        world->objects = detail::placeObjects(*world, random);
        finishWorld(*world);
        return World(world);
    }

    World makeFlatWorld(const FlatWorldSpec &spec)
    {
        throwIfInvalid(spec, "FlatWorldSpec");
        auto world = std::make_shared<detail::WorldData>();
        world->scenario = Scenario::Paved;
        world->noise_seed = detail::streamSeed(0, 999);
        world->recipe.plain_ground = spec.ground;
        world->recipe.plain_height = spec.height;
        world->recipe.half_width = spec.route_half_width;
        world->recipe.shoulder = 0.0;
        world->recipe.tall_grass_threshold = -2.0;  // a tall-grass ground is tall grass at full height everywhere
        world->lighting = spec.lighting;
        world->bounds = WorldBounds{-spec.half_size, -spec.half_size, spec.half_size, spec.half_size};
        world->route = detail::makeCircleRoute(spec.route_radius, spec.route_half_width);
        const std::vector<double> profile(world->route.points.size(), spec.height);
        world->road =
            detail::makeRoadFields(world->route, profile, blankGrid(world->bounds, 0.0f), spec.route_half_width + 2.0);
        world->height = blankGrid(world->bounds, static_cast<float>(spec.height));
        world->objects = spec.objects;
        finishWorld(*world);
        return World(world);
    }
}  // namespace trav::sim

namespace trav::sim::detail
{
    double Patch::normalisedRadius(double x, double y) const
    {
        const double r = (Eigen::Vector2d(x, y) - centre).norm() / radius;
        return r * (1.0 + edge_noise * valueNoise(seed, x / 2.5, y / 2.5));
    }

    RoadSample WorldData::roadAt(double x, double y) const
    {
        RoadSample sample;
        sample.distance = road.distance.sample(x, y);
        sample.lateral = road.lateral.sample(x, y);
        sample.z = road.z.sample(x, y);
        sample.s = road.s.sample(x, y);
        return sample;
    }

    const Patch *WorldData::patchAt(double x, double y, bool on_road) const
    {
        for (const Patch &patch : patches)
        {
            if (on_road && !patch.on_road)
                continue;
            const double reach = patch.reach(1.0);
            if ((Eigen::Vector2d(x, y) - patch.centre).squaredNorm() < reach * reach && patch.contains(x, y))
                return &patch;
        }
        return nullptr;
    }
}  // namespace trav::sim::detail
