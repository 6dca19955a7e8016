#include "Raycast.h"

#include "Materials.h"
#include "Noise.h"
#include "Objects.h"

#include <cmath>
#include <limits>

namespace trav::sim::detail
{
    namespace
    {
        constexpr double kAssumedMaxGradient = 1.0;    ///< marching steps assume slopes up to 45 deg
        constexpr double kMaxStep = 3.0;               ///< [m]
        constexpr double kVegetationStep = 0.04;       ///< [m]
        constexpr double kMinVegetation = 0.005;       ///< thinner vegetation is ignored [m]
        constexpr double kShadingHalfBaseline = 0.15;  ///< [m]
        constexpr int kBisections = 12;

        struct Ray
        {
            Eigen::Vector3d origin;
            Eigen::Vector3d direction;
            Eigen::Vector3d at(double t) const
            {
                return origin + t * direction;
            }
        };

        struct TerrainHit
        {
            double t = 0.0;
            SurfaceClass surface = SurfaceClass::Dirt;
            Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
            double vegetation_depth = 0.0;
        };

        /// A hit, or where the ray left the vegetation to go on marching.
        struct VegetationResult
        {
            std::optional<TerrainHit> hit;
            double exit_t = 0.0;
        };

        struct ObjectHit
        {
            double t = 0.0;
            Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
            std::uint32_t primitive = 0;
        };

        double gapAbove(const NodeGrid &grid, const Ray &ray, double t)
        {
            const Eigen::Vector3d p = ray.at(t);
            return p.z() - grid.sample(p.x(), p.y());
        }

        /// The parameter where gapAbove(grid) changes sign between a (> 0) and b (<= 0).
        double refine(const NodeGrid &grid, const Ray &ray, double a, double b)
        {
            double ga = gapAbove(grid, ray, a);
            double gb = gapAbove(grid, ray, b);
            for (int i = 0; i < kBisections; ++i)
            {
                const double mid = 0.5 * (a + b);
                const double gm = gapAbove(grid, ray, mid);
                if (gm > 0.0)
                {
                    a = mid;
                    ga = gm;
                }
                else
                {
                    b = mid;
                    gb = gm;
                }
            }
            return ga - gb > 0.0 ? a + (b - a) * ga / (ga - gb) : b;
        }

        /// [t0, t1] of the ray inside the world's box (xy bounds, z from the lowest ground to the highest
        /// vegetation top), clipped to [0, max_range]; empty when t0 > t1.
        std::pair<double, double> clipToTerrain(const WorldData &world, const Ray &ray, double max_range)
        {
            const Eigen::Vector3d low(world.bounds.min_x, world.bounds.min_y, world.min_height - 0.5);
            const Eigen::Vector3d high(world.bounds.max_x, world.bounds.max_y, world.max_top + 0.5);
            double t0 = 0.0;
            double t1 = max_range;
            for (int axis = 0; axis < 3; ++axis)
            {
                const double o = ray.origin[axis];
                const double d = ray.direction[axis];
                if (std::abs(d) < 1e-15)
                {
                    if (o < low[axis] || o > high[axis])
                        return {1.0, 0.0};
                    continue;
                }
                double a = (low[axis] - o) / d;
                double b = (high[axis] - o) / d;
                if (a > b)
                    std::swap(a, b);
                t0 = std::max(t0, a);
                t1 = std::min(t1, b);
            }
            return {t0, t1};
        }

        TerrainHit groundHit(const WorldData &world, const Ray &ray, double t)
        {
            const Eigen::Vector3d p = ray.at(t);
            TerrainHit hit;
            hit.t = t;
            hit.surface = groundMaterial(world, p.x(), p.y());
            hit.normal = groundNormal(world, p.x(), p.y(), kShadingHalfBaseline);
            return hit;
        }

        TerrainHit vegetationHit(const WorldData &world, const Ray &ray, double t, SurfaceClass plant,
                                 std::uint64_t seed)
        {
            const Eigen::Vector3d p = ray.at(t);
            TerrainHit hit;
            hit.t = t;
            hit.surface = plant;
            const double tilt_x = 2.0 * unitFromHash(mix64(seed ^ 0x51ull)) - 1.0;
            const double tilt_y = 2.0 * unitFromHash(mix64(seed ^ 0xA7ull)) - 1.0;
            hit.normal =
                (groundNormal(world, p.x(), p.y(), kShadingHalfBaseline) + 0.8 * Eigen::Vector3d(tilt_x, tilt_y, 0.0))
                    .normalized();
            hit.vegetation_depth = std::max(0.0, world.top.sample(p.x(), p.y()) - p.z());
            return hit;
        }

        /// The plant at a place with vegetation of `height` [m]: its material when that is a grass; tall grass
        /// where the vegetation top of a tall-grass patch reaches over the patch's edge; else none (the
        /// vegetation grid's interpolation over a neighbouring material, seen as that ground).
        std::optional<SurfaceClass> vegetationClassAt(const WorldData &world, double x, double y, double height)
        {
            const SurfaceClass material = groundMaterial(world, x, y);
            if (material == SurfaceClass::TallGrass || material == SurfaceClass::ShortGrass)
                return material;
            if (height > 0.15)
                return SurfaceClass::TallGrass;
            return std::nullopt;
        }

        /// Follows the ray inside the vegetation from its entry at `t` with a random free path.
        VegetationResult traverseVegetation(const WorldData &world, const Ray &ray, double t, double t_end,
                                            SurfaceClass plant, std::uint64_t seed)
        {
            const double density = vegetationDensity(plant);
            const double free_path = -std::log(1.0 - unitFromHash(seed)) / density;
            double travelled = 0.0;
            while (t < t_end)
            {
                const double step = std::min(kVegetationStep, t_end - t);
                if (travelled + step >= free_path)
                {
                    const double t_hit = t + (free_path - travelled);
                    if (gapAbove(world.height, ray, t_hit) > 0.0)
                        return {vegetationHit(world, ray, t_hit, plant, seed), 0.0};
                    return {groundHit(world, ray, refine(world.height, ray, t, t_hit)), 0.0};
                }
                const double next = t + step;
                if (gapAbove(world.height, ray, next) <= 0.0)
                    return {groundHit(world, ray, refine(world.height, ray, t, next)), 0.0};
                if (gapAbove(world.top, ray, next) > 0.0)
                    return {std::nullopt, next};
                travelled += step;
                t = next;
            }
            return {std::nullopt, t_end};
        }

        /// At an entry into the top surface: the ground (no vegetation there) or the vegetation's result.
        VegetationResult enterSurface(const WorldData &world, const Ray &ray, double t, double t_end,
                                      std::uint64_t seed)
        {
            const Eigen::Vector3d p = ray.at(t);
            const double vegetation = world.top.sample(p.x(), p.y()) - world.height.sample(p.x(), p.y());
            if (gapAbove(world.height, ray, t) <= kMinVegetation || vegetation < kMinVegetation)
                return {groundHit(world, ray, t), 0.0};
            const std::optional<SurfaceClass> plant = vegetationClassAt(world, p.x(), p.y(), vegetation);
            if (!plant)
                return {groundHit(world, ray, t), 0.0};
            return traverseVegetation(world, ray, t, t_end, *plant, seed);
        }

        std::optional<TerrainHit> marchTerrain(const WorldData &world, const Ray &ray, double max_range,
                                               std::uint64_t seed)
        {
            const auto [t_begin, t_end] = clipToTerrain(world, ray, max_range);
            if (t_begin > t_end)
                return std::nullopt;
            const double rate = std::abs(ray.direction.z()) + kAssumedMaxGradient * ray.direction.head<2>().norm();
            double t = t_begin;
            double gap = gapAbove(world.top, ray, t);
            int entries = 0;
            if (gap <= 0.0)
            {
                if (gapAbove(world.height, ray, t) <= 0.0)
                    return groundHit(world, ray, t);
                gap = 1e-9;
            }
            while (t < t_end)
            {
                const double step = std::clamp(gap / rate, 0.02 + 0.005 * t, kMaxStep);
                const double next = std::min(t + step, t_end);
                const double next_gap = gapAbove(world.top, ray, next);
                if (next_gap > 0.0)
                {
                    t = next;
                    gap = next_gap;
                    continue;
                }
                const double entry = refine(world.top, ray, t, next);
                const VegetationResult result =
                    enterSurface(world, ray, entry, t_end, mix64(seed + static_cast<std::uint64_t>(++entries)));
                if (result.hit)
                    return result.hit;
                t = result.exit_t;
                gap = std::max(1e-9, gapAbove(world.top, ray, t));
            }
            return std::nullopt;
        }

        /// [t_in, t_out] of the ray over the grid's xy extent within [0, t_limit].
        std::pair<double, double> clipToGrid(const ObjectGrid &grid, const Ray &ray, double t_limit)
        {
            double t0 = 0.0;
            double t1 = t_limit;
            const double low[2] = {grid.x0, grid.y0};
            const double high[2] = {grid.x0 + grid.nx * grid.cell, grid.y0 + grid.ny * grid.cell};
            for (int axis = 0; axis < 2; ++axis)
            {
                const double o = ray.origin[axis];
                const double d = ray.direction[axis];
                if (std::abs(d) < 1e-15)
                {
                    if (o < low[axis] || o > high[axis])
                        return {1.0, 0.0};
                    continue;
                }
                double a = (low[axis] - o) / d;
                double b = (high[axis] - o) / d;
                if (a > b)
                    std::swap(a, b);
                t0 = std::max(t0, a);
                t1 = std::min(t1, b);
            }
            return {t0, t1};
        }

        void testCell(const WorldData &world, int cell, const Ray &ray, double t_in, double t_out,
                      std::optional<ObjectHit> &best, double &t_best)
        {
            const ObjectGrid &grid = world.object_grid;
            const std::size_t index = static_cast<std::size_t>(cell);
            if (grid.offsets[index] == grid.offsets[index + 1])
                return;
            const double z_low = std::min(ray.at(t_in).z(), ray.at(t_out).z());
            if (z_low > grid.max_top[index])
                return;
            for (std::uint32_t k = grid.offsets[index]; k < grid.offsets[index + 1]; ++k)
            {
                const Primitive &primitive = world.primitives[grid.items[k]];
                if (const auto hit = intersect(primitive, ray.origin, ray.direction, 1e-6, t_best))
                {
                    t_best = hit->t;
                    best = ObjectHit{hit->t, hit->normal, grid.items[k]};
                }
            }
        }

        /// Walks the ray through the object grid (2D DDA) up to t_limit.
        std::optional<ObjectHit> traceObjects(const WorldData &world, const Ray &ray, double t_limit)
        {
            const ObjectGrid &grid = world.object_grid;
            if (grid.items.empty() || (ray.direction.z() >= 0.0 && ray.origin.z() > world.max_object_top))
                return std::nullopt;
            const auto [t_in, t_out] = clipToGrid(grid, ray, t_limit);
            if (t_in > t_out)
                return std::nullopt;
            const Eigen::Vector3d start = ray.at(t_in);
            int ix = std::clamp(static_cast<int>(std::floor((start.x() - grid.x0) / grid.cell)), 0, grid.nx - 1);
            int iy = std::clamp(static_cast<int>(std::floor((start.y() - grid.y0) / grid.cell)), 0, grid.ny - 1);
            const double dx = ray.direction.x();
            const double dy = ray.direction.y();
            const int step_x = dx > 0.0 ? 1 : -1;
            const int step_y = dy > 0.0 ? 1 : -1;
            const double inf = std::numeric_limits<double>::infinity();
            const double delta_x = std::abs(dx) > 1e-15 ? grid.cell / std::abs(dx) : inf;
            const double delta_y = std::abs(dy) > 1e-15 ? grid.cell / std::abs(dy) : inf;
            const auto boundary = [&](int i, double o, double d, double origin0) {
                return std::abs(d) > 1e-15 ? (origin0 + (i + (d > 0.0 ? 1 : 0)) * grid.cell - o) / d : inf;
            };
            double next_x = boundary(ix, ray.origin.x(), dx, grid.x0);
            double next_y = boundary(iy, ray.origin.y(), dy, grid.y0);
            std::optional<ObjectHit> best;
            double t_best = t_limit;
            double t_cell = t_in;
            while (t_cell <= std::min(t_out, t_best))
            {
                const double t_leave = std::min({next_x, next_y, t_out});
                testCell(world, iy * grid.nx + ix, ray, t_cell, std::min(t_leave, t_best), best, t_best);
                if (t_leave >= t_out)
                    break;
                t_cell = t_leave;
                if (next_x < next_y)
                {
                    ix += step_x;
                    next_x += delta_x;
                }
                else
                {
                    iy += step_y;
                    next_y += delta_y;
                }
                if (ix < 0 || iy < 0 || ix >= grid.nx || iy >= grid.ny)
                    break;
            }
            return best;
        }

        Eigen::Vector3d facing(const Eigen::Vector3d &normal, const Eigen::Vector3d &direction)
        {
            return normal.dot(direction) > 0.0 ? Eigen::Vector3d(-normal) : normal;
        }
    }  // namespace

    Eigen::Vector3d groundNormal(const WorldData &world, double x, double y, double half_baseline)
    {
        const NodeGrid &h = world.height;
        const double gx = (h.sample(x + half_baseline, y) - h.sample(x - half_baseline, y)) / (2.0 * half_baseline);
        const double gy = (h.sample(x, y + half_baseline) - h.sample(x, y - half_baseline)) / (2.0 * half_baseline);
        return Eigen::Vector3d(-gx, -gy, 1.0).normalized();
    }

    std::optional<RayHit> castRay(const WorldData &world, const Eigen::Vector3d &origin,
                                  const Eigen::Vector3d &direction, double max_range, const RaycastOptions &options)
    {
        const Ray ray{origin, direction};
        const std::optional<TerrainHit> terrain = marchTerrain(world, ray, max_range, options.seed);
        const std::optional<ObjectHit> object = traceObjects(world, ray, terrain ? terrain->t : max_range);
        if (!terrain && !object)
            return std::nullopt;
        RayHit hit;
        if (object)
        {
            const Primitive &primitive = world.primitives[object->primitive];
            hit.distance = object->t;
            hit.point = ray.at(object->t);
            hit.normal = facing(object->normal, direction);
            hit.surface = primitive.object.surface;
            hit.object = true;
            if (options.colour)
                hit.colour = objectAlbedo(world, primitive, hit.point, hit.normal);
            return hit;
        }
        hit.distance = terrain->t;
        hit.point = ray.at(terrain->t);
        hit.normal = facing(terrain->normal, direction);
        hit.surface = terrain->surface;
        if (options.colour)
            hit.colour = groundAlbedo(world, terrain->surface, hit.point.x(), hit.point.y(), terrain->vegetation_depth);
        return hit;
    }
}  // namespace trav::sim::detail
