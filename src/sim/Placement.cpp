#include "Placement.h"

#include "Units.h"
#include "Materials.h"
#include "RouteBuilder.h"

#include <cmath>

namespace trav::sim::detail
{
    namespace
    {
        constexpr double kHectare = 10000.0;

        /// How many of one kind of patch, how big, and where.
        struct PatchSpec
        {
            SurfaceClass surface;
            int count;
            double min_radius;
            double max_radius;
            bool flatten;
            double level_offset;  ///< [m] below the natural height at the centre
            bool on_road;
            double shallow_look_chance;  ///< water only
        };

        /// How many objects of each kind per hectare.
        struct Densities
        {
            double trees = 0.0;
            double conifer_share = 0.3;
            double bushes = 0.0;
            double rocks = 0.0;
            double bumps = 0.0;
            int fences = 0;
            int guard_rails = 0;
            int buildings = 0;
            int walls = 0;
            int hedges = 0;
            bool kerbs = false;
            bool street_trees = false;
        };

        std::vector<PatchSpec> patchSpecs(Scenario scenario)
        {
            using S = SurfaceClass;
            switch (scenario)
            {
            case Scenario::Paved:
                return {{S::Water, 3, 3.0, 7.0, true, 0.0, false, 0.3},
                        {S::DeepMud, 4, 3.0, 6.0, true, 0.03, false, 0.0},
                        {S::Asphalt, 3, 6.0, 10.0, false, 0.0, false, 0.0},
                        {S::Concrete, 2, 5.0, 8.0, false, 0.0, false, 0.0}};
            case Scenario::MountainRoad:
                return {{S::Water, 2, 1.5, 3.0, true, 0.0, false, 0.8},
                        {S::DeepMud, 4, 1.5, 3.5, true, 0.03, false, 0.0},
                        {S::ShallowMud, 5, 1.2, 2.5, false, 0.0, true, 0.0}};
            case Scenario::OffroadSummer:
                return {{S::Water, 6, 3.0, 8.0, true, 0.0, false, 0.4},
                        {S::DeepMud, 7, 2.0, 5.0, true, 0.03, false, 0.0},
                        {S::ShallowMud, 7, 1.2, 2.5, false, 0.0, true, 0.0},
                        {S::ShallowMud, 5, 1.5, 4.0, false, 0.0, false, 0.0}};
            case Scenario::OffroadWinter:
                return {{S::Ice, 4, 4.0, 8.0, true, 0.0, false, 0.0},
                        {S::Water, 2, 3.0, 6.0, true, 0.0, false, 0.0},
                        {S::DeepSnow, 9, 3.0, 7.0, true, 0.0, false, 0.0}};
            case Scenario::MaterialSwitch:
                return {{S::Water, 4, 3.0, 7.0, true, 0.0, false, 0.4},
                        {S::DeepMud, 5, 2.0, 5.0, true, 0.03, false, 0.0},
                        {S::ShallowMud, 6, 1.2, 2.5, false, 0.0, true, 0.0}};
            }
            return {};
        }

        Densities densitiesFor(Scenario scenario)
        {
            Densities d;
            switch (scenario)
            {
            case Scenario::Paved:
                d.trees = 6.0;
                d.bushes = 12.0;
                d.rocks = 2.0;
                d.bumps = 20.0;
                d.fences = 4;
                d.buildings = 16;
                d.walls = 9;
                d.hedges = 7;
                d.kerbs = true;
                d.street_trees = true;
                break;
            case Scenario::MountainRoad:
                d.trees = 14.0;
                d.conifer_share = 0.85;
                d.bushes = 30.0;
                d.rocks = 110.0;
                d.bumps = 60.0;
                d.fences = 1;
                d.guard_rails = 3;
                break;
            case Scenario::OffroadSummer:
                d.trees = 38.0;
                d.bushes = 85.0;
                d.rocks = 12.0;
                d.bumps = 80.0;
                d.fences = 4;
                break;
            case Scenario::OffroadWinter:
                d.trees = 38.0;
                d.conifer_share = 0.5;
                d.bushes = 70.0;
                d.rocks = 14.0;
                d.bumps = 60.0;
                d.fences = 3;
                break;
            case Scenario::MaterialSwitch:
                d.trees = 30.0;
                d.bushes = 70.0;
                d.rocks = 15.0;
                d.bumps = 70.0;
                d.fences = 3;
                break;
            }
            return d;
        }

        double naturalSlope(const NaturalTerrain &terrain, const Eigen::Vector2d &p)
        {
            const double dx = terrain.heightAt(p.x() + 1.0, p.y()) - terrain.heightAt(p.x() - 1.0, p.y());
            const double dy = terrain.heightAt(p.x(), p.y() + 1.0) - terrain.heightAt(p.x(), p.y() - 1.0);
            return std::hypot(dx, dy) / 2.0;
        }

        Patch randomPatch(const WorldData &world, const NaturalTerrain &terrain, const PatchSpec &spec, Random &random)
        {
            const Recipe &recipe = world.recipe;
            Patch patch;
            patch.surface = spec.surface;
            patch.on_road = spec.on_road;
            patch.radius = random.uniform(spec.min_radius, spec.max_radius);
            patch.edge_noise = 0.25;
            patch.seed = hash3(world.noise_seed, static_cast<std::int64_t>(random.uniform() * 1e9), 77);
            patch.look = random.chance(spec.shallow_look_chance) ? 0.75f : 0.25f;
            const double s = random.uniform(0.0, world.route.length);
            const double side = random.chance(0.5) ? 1.0 : -1.0;
            if (spec.on_road)
                patch.centre = besideRoute(world.route, s, random.uniform(-1.2, 1.2));
            else
            {
                const double reach = patch.reach(spec.flatten ? 1.4 : 1.0);
                const double clearance = recipe.half_width + recipe.shoulder + reach + 0.5;
                patch.centre = besideRoute(world.route, s, side * (clearance + random.uniform(0.0, 22.0)));
            }
            if (spec.flatten)
                patch.level = terrain.heightAt(patch.centre.x(), patch.centre.y()) - spec.level_offset;
            return patch;
        }

        bool patchFits(const WorldData &world, const NaturalTerrain &terrain, const PatchSpec &spec, const Patch &patch)
        {
            if (!world.bounds.contains(patch.centre.x(), patch.centre.y()))
                return false;
            if (spec.flatten && naturalSlope(terrain, patch.centre) > 0.18)
                return false;
            if (spec.on_road)
                return true;
            const double reach = patch.reach(spec.flatten ? 1.4 : 1.0);
            return distanceToRoute(world.route, patch.centre) >=
                   world.recipe.half_width + world.recipe.shoulder + reach;
        }

        /// Objects under construction, with the ground queries they need.
        class Placer
        {
        public:
            Placer(const WorldData &world, Random &random)
              : world_(world)
              , random_(random)
              , area_ha_((world.bounds.max_x - world.bounds.min_x) * (world.bounds.max_y - world.bounds.min_y) /
                         kHectare)
            {
            }

            std::vector<WorldObject> take()
            {
                return std::move(objects_);
            }

            void scatter(const Densities &d)
            {
                scatterTrees(d.trees, d.conifer_share);
                scatterBushes(d.bushes);
                scatterRocks(d.rocks);
                scatterBumps(d.bumps);
                for (int i = 0; i < d.fences; ++i)
                    fence(false);
                for (int i = 0; i < d.guard_rails; ++i)
                    fence(true);
                for (int i = 0; i < d.buildings; ++i)
                    building();
                for (int i = 0; i < d.walls; ++i)
                    wall();
                for (int i = 0; i < d.hedges; ++i)
                    hedge();
                if (d.kerbs)
                    kerbs();
                if (d.street_trees)
                    streetTrees();
            }

        private:
            double ground(double x, double y) const
            {
                return world_.height.sample(x, y);
            }
            double corridor() const
            {
                return world_.recipe.half_width + world_.recipe.shoulder;
            }
            bool freeGround(const Eigen::Vector2d &p, double clearance) const
            {
                if (!world_.bounds.contains(p.x(), p.y()))
                    return false;
                if (world_.roadAt(p.x(), p.y()).distance < std::min(clearance, world_.road.influence - 0.1))
                    return false;
                const SurfaceClass surface = groundMaterial(world_, p.x(), p.y());
                return surface != SurfaceClass::Water && surface != SurfaceClass::Ice &&
                       surface != SurfaceClass::DeepMud && surface != SurfaceClass::DeepSnow;
            }
            Eigen::Vector2d randomPoint()
            {
                const WorldBounds &b = world_.bounds;
                return {random_.uniform(b.min_x, b.max_x), random_.uniform(b.min_y, b.max_y)};
            }
            int countFor(double per_hectare)
            {
                return static_cast<int>(std::lround(per_hectare * area_ha_));
            }
            void add(ObjectShape shape, SurfaceClass surface, const Eigen::Vector3d &centre,
                     const Eigen::Vector3d &half, double yaw, float tint)
            {
                WorldObject object;
                object.shape = shape;
                object.surface = surface;
                object.centre = centre;
                object.half_extents = half;
                object.yaw = yaw;
                object.tint = tint;
                objects_.push_back(object);
            }

            void tree(const Eigen::Vector2d &p, bool conifer, double canopy_radius, double canopy_bottom)
            {
                const double z = ground(p.x(), p.y());
                const double rz = conifer ? random_.uniform(2.5, 4.0) : random_.uniform(1.8, 3.0);
                const double canopy_z = z + canopy_bottom + rz;
                const double trunk_radius = random_.uniform(0.12, 0.3);
                const double trunk_bottom = z - 0.3;
                const double trunk_top = canopy_z + 0.3 * rz;
                add(ObjectShape::Cylinder, SurfaceClass::TreeTrunk, {p.x(), p.y(), 0.5 * (trunk_bottom + trunk_top)},
                    {trunk_radius, trunk_radius, 0.5 * (trunk_top - trunk_bottom)}, 0.0,
                    static_cast<float>(random_.uniform()));
                const double squash = random_.uniform(0.8, 1.0);
                add(ObjectShape::Ellipsoid, SurfaceClass::TreeCanopy, {p.x(), p.y(), canopy_z},
                    {canopy_radius, canopy_radius * squash, rz}, random_.uniform(0.0, kTwoPi),
                    conifer ? static_cast<float>(random_.uniform(0.55, 1.0))
                            : static_cast<float>(random_.uniform(0.0, 0.45)));
            }

            void scatterTrees(double per_hectare, double conifer_share)
            {
                const std::uint64_t forest = noiseSeed(world_, NoiseStream::Forest);
                const int wanted = countFor(per_hectare);
                for (int attempt = 0, placed = 0; placed < wanted && attempt < 20 * wanted + 20; ++attempt)
                {
                    const Eigen::Vector2d p = randomPoint();
                    const bool conifer = random_.chance(conifer_share);
                    const double radius = conifer ? random_.uniform(1.2, 2.0) : random_.uniform(2.0, 3.5);
                    const double bottom = conifer ? random_.uniform(0.4, 1.4) : random_.uniform(1.5, 3.5);
                    const bool in_forest = random_.chance(smoothstep(-0.35, 0.35, fbm(forest, p.x(), p.y(), 30.0, 2)));
                    if (!in_forest || !freeGround(p, corridor() + radius + 0.6))
                        continue;
                    tree(p, conifer, radius, bottom);
                    ++placed;
                }
            }

            void bush(const Eigen::Vector2d &p, double rx, double ry, double rz)
            {
                const double z = ground(p.x(), p.y());
                add(ObjectShape::Ellipsoid, SurfaceClass::Bush, {p.x(), p.y(), z + 0.6 * rz}, {rx, ry, rz},
                    random_.uniform(0.0, kTwoPi), static_cast<float>(random_.uniform()));
            }

            void scatterBushes(double per_hectare)
            {
                for (int i = 0; i < countFor(per_hectare); ++i)
                {
                    const Eigen::Vector2d p = randomPoint();
                    const double rx = random_.uniform(0.5, 1.5);
                    if (freeGround(p, corridor() + rx + 0.4))
                        bush(p, rx, rx * random_.uniform(0.6, 1.0), random_.uniform(0.4, 1.0));
                }
            }

            void scatterRocks(double per_hectare)
            {
                for (int i = 0; i < countFor(per_hectare); ++i)
                {
                    const Eigen::Vector2d p = randomPoint();
                    const double r = random_.uniform(0.25, 1.3);
                    if (!freeGround(p, corridor() + r + 0.4))
                        continue;
                    const double rz = r * random_.uniform(0.5, 0.9);
                    const double z = ground(p.x(), p.y()) + rz * random_.uniform(-0.3, 0.2);
                    add(ObjectShape::Ellipsoid, SurfaceClass::Rock, {p.x(), p.y(), z},
                        {r, r * random_.uniform(0.6, 1.0), rz}, random_.uniform(0.0, kTwoPi),
                        static_cast<float>(random_.uniform()));
                }
            }

            void scatterBumps(double per_hectare)
            {
                constexpr double kBumpDepth = 0.25;  // semi-axis in z [m]
                for (int i = 0; i < countFor(per_hectare); ++i)
                {
                    const Eigen::Vector2d p = randomPoint();
                    if (!freeGround(p, 0.0))
                        continue;
                    const double top = random_.uniform(0.04, 0.085);
                    const double rx = random_.uniform(0.4, 1.2);
                    add(ObjectShape::Ellipsoid, SurfaceClass::Bump,
                        {p.x(), p.y(), ground(p.x(), p.y()) + top - kBumpDepth},
                        {rx, rx * random_.uniform(0.5, 0.9), kBumpDepth}, random_.uniform(0.0, kTwoPi), 0.5f);
                }
            }

            /// A fence or a guard rail along the road: posts every 2.5 m and rails / wires between them.
            void fence(bool guard_rail)
            {
                const Route &route = world_.route;
                const double s0 = random_.uniform(0.0, route.length);
                const double length = random_.uniform(15.0, 40.0);
                const double side = random_.chance(0.5) ? 1.0 : -1.0;
                const double offset = side * (corridor() + (guard_rail ? 0.5 : random_.uniform(2.0, 8.0)));
                const bool planks = guard_rail || random_.chance(0.5);
                const float tint = guard_rail ? 0.9f : static_cast<float>(random_.uniform(0.0, 0.5));
                std::vector<Eigen::Vector2d> posts;
                for (double s = s0; s <= s0 + length; s += 2.5)
                    posts.push_back(besideRoute(route, s, offset));
                for (const Eigen::Vector2d &p : posts)
                    if (!freeGround(p, corridor() + 0.3))
                        return;
                for (const Eigen::Vector2d &p : posts)
                {
                    const double z = ground(p.x(), p.y());
                    add(ObjectShape::Cylinder, SurfaceClass::Fence, {p.x(), p.y(), z + 0.45}, {0.06, 0.06, 0.75}, 0.0,
                        tint);
                }
                for (std::size_t k = 0; k + 1 < posts.size(); ++k)
                    rails(posts[k], posts[k + 1], planks, guard_rail, tint);
            }

            void rails(const Eigen::Vector2d &a, const Eigen::Vector2d &b, bool planks, bool guard_rail, float tint)
            {
                const Eigen::Vector2d mid = 0.5 * (a + b);
                const double half_length = 0.5 * (b - a).norm();
                const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
                const double z = ground(mid.x(), mid.y());
                const std::vector<double> heights = guard_rail ? std::vector<double>{0.6}
                                                    : planks   ? std::vector<double>{0.45, 0.95}
                                                               : std::vector<double>{0.4, 0.75, 1.1};
                const double half_height = guard_rail ? 0.15 : planks ? 0.06 : 0.008;
                const double half_thickness = planks ? 0.02 : 0.008;
                for (const double h : heights)
                    add(ObjectShape::Box, SurfaceClass::Fence, {mid.x(), mid.y(), z + h},
                        {half_length, half_thickness, half_height}, yaw, tint);
            }

            /// A box standing beside the road (a building or a wall), or nothing when it does not fit.
            bool boxBeside(SurfaceClass surface, double s, double offset, const Eigen::Vector3d &half, double clearance)
            {
                const RoutePoint &point = world_.route.at(s);
                const Eigen::Vector2d centre = besideRoute(world_.route, s, offset);
                const double c = std::cos(point.heading);
                const double sn = std::sin(point.heading);
                double lowest = ground(centre.x(), centre.y());
                for (const double u : {-1.0, 1.0})
                    for (const double v : {-1.0, 0.0, 1.0})
                    {
                        const Eigen::Vector2d corner = centre + Eigen::Vector2d(c * u * half.x() - sn * v * half.y(),
                                                                                sn * u * half.x() + c * v * half.y());
                        if (!freeGround(corner, clearance) || overlapsBuilding(corner))
                            return false;
                        lowest = std::min(lowest, ground(corner.x(), corner.y()));
                    }
                add(ObjectShape::Box, surface, {centre.x(), centre.y(), lowest - 0.5 + half.z()},
                    {half.x(), half.y(), half.z()}, point.heading, static_cast<float>(random_.uniform()));
                return true;
            }

            bool overlapsBuilding(const Eigen::Vector2d &p) const
            {
                for (const WorldObject &object : objects_)
                    if ((object.surface == SurfaceClass::Building || object.surface == SurfaceClass::Wall) &&
                        (p - object.centre.head<2>()).norm() < object.half_extents.head<2>().norm() + 1.0)
                        return true;
                return false;
            }

            void building()
            {
                for (int attempt = 0; attempt < 20; ++attempt)
                {
                    const double depth = random_.uniform(6.0, 12.0);
                    const double width = random_.uniform(8.0, 16.0);
                    const double height = random_.uniform(3.5, 10.0);
                    const double side = random_.chance(0.5) ? 1.0 : -1.0;
                    const double offset = side * (corridor() + random_.uniform(4.0, 14.0) + depth / 2.0);
                    if (boxBeside(SurfaceClass::Building, random_.uniform(0.0, world_.route.length), offset,
                                  {width / 2.0, depth / 2.0, (height + 0.5) / 2.0}, corridor() + 2.0))
                        return;
                }
            }

            void wall()
            {
                for (int attempt = 0; attempt < 20; ++attempt)
                {
                    const double length = random_.uniform(6.0, 18.0);
                    const double height = random_.uniform(1.2, 2.2);
                    const double side = random_.chance(0.5) ? 1.0 : -1.0;
                    const double offset = side * (corridor() + random_.uniform(1.5, 4.0));
                    if (boxBeside(SurfaceClass::Wall, random_.uniform(0.0, world_.route.length), offset,
                                  {length / 2.0, 0.125, (height + 0.5) / 2.0}, corridor() + 1.0))
                        return;
                }
            }

            void hedge()
            {
                const double s0 = random_.uniform(0.0, world_.route.length);
                const double length = random_.uniform(8.0, 25.0);
                const double side = random_.chance(0.5) ? 1.0 : -1.0;
                const double offset = side * (corridor() + random_.uniform(1.2, 3.0));
                for (double s = s0; s <= s0 + length; s += 0.8)
                {
                    const Eigen::Vector2d p = besideRoute(world_.route, s, offset);
                    const double r = random_.uniform(0.5, 0.75);
                    if (freeGround(p, corridor() + r + 0.2))
                        bush(p, r, r, random_.uniform(0.6, 0.9));
                }
            }

            void kerbs()
            {
                const Route &route = world_.route;
                const double half = world_.recipe.half_width;
                for (double s = 0.0; s < route.length; s += 2.0)
                    for (const double side : {1.0, -1.0})
                    {
                        const Eigen::Vector2d p = besideRoute(route, s + 1.0, side * (half + 0.075));
                        const double z = ground(p.x(), p.y());
                        add(ObjectShape::Box, SurfaceClass::Kerb, {p.x(), p.y(), z - 0.1}, {1.02, 0.075, 0.1 + 0.08},
                            route.at(s + 1.0).heading, 0.5f);
                    }
            }

            void streetTrees()
            {
                const Route &route = world_.route;
                for (double s = 0.0; s < route.length; s += random_.uniform(10.0, 16.0))
                    for (const double side : {1.0, -1.0})
                    {
                        const Eigen::Vector2d p = besideRoute(route, s, side * (corridor() + 1.2));
                        if (random_.chance(0.55) && freeGround(p, corridor() + 1.0))
                            tree(p, false, random_.uniform(1.8, 2.8), random_.uniform(2.7, 3.5));
                    }
            }

            const WorldData &world_;
            Random &random_;
            double area_ha_;
            std::vector<WorldObject> objects_;
        };
    }  // namespace

    std::vector<Patch> placePatches(const WorldData &world, const NaturalTerrain &terrain, Random &random)
    {
        std::vector<Patch> patches;
        for (const PatchSpec &spec : patchSpecs(world.scenario))
            for (int i = 0; i < spec.count; ++i)
                for (int attempt = 0; attempt < 30; ++attempt)
                {
                    Patch patch = randomPatch(world, terrain, spec, random);
                    if (patchFits(world, terrain, spec, patch))
                    {
                        patches.push_back(patch);
                        break;
                    }
                }
        return patches;
    }

    std::vector<WorldObject> placeObjects(const WorldData &world, Random &random)
    {
        Placer placer(world, random);
        placer.scatter(densitiesFor(world.scenario));
        return placer.take();
    }
}  // namespace trav::sim::detail
