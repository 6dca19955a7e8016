#include "Terrain.h"

#include "Units.h"
#include "Materials.h"
#include "RouteBuilder.h"

#include <cmath>

namespace trav::sim::detail
{
    namespace
    {
        constexpr double kKerbHeight = 0.09;  ///< sidewalk above the asphalt [m]

        double rollingHeight(std::uint64_t seed, double x, double y)
        {
            return 7.0 * fbm(streamSeed(seed, 1), x, y, 110.0, 3) + 1.3 * fbm(streamSeed(seed, 2), x, y, 24.0, 3) +
                   0.10 * fbm(streamSeed(seed, 3), x, y, 3.5, 2) + 0.03 * fbm(streamSeed(seed, 4), x, y, 1.2, 2);
        }

        double gentleHeight(std::uint64_t seed, double x, double y)
        {
            return 1.5 * fbm(streamSeed(seed, 1), x, y, 120.0, 2) + 0.6 * fbm(streamSeed(seed, 2), x, y, 35.0, 2) +
                   0.03 * fbm(streamSeed(seed, 3), x, y, 2.5, 2);
        }

        double mountainHeight(std::uint64_t seed, double x, double y)
        {
            const double r2 = (x * x + y * y) / (80.0 * 80.0);
            return 48.0 * std::exp(-r2) + 6.0 * fbm(streamSeed(seed, 1), x, y, 50.0, 3) +
                   0.8 * fbm(streamSeed(seed, 2), x, y, 10.0, 3) + 0.06 * fbm(streamSeed(seed, 3), x, y, 2.0, 2);
        }

        double knollHeight(const std::vector<Knoll> &knolls, double x, double y)
        {
            double sum = 0.0;
            for (const Knoll &knoll : knolls)
            {
                const double d2 = (Eigen::Vector2d(x, y) - knoll.centre).squaredNorm() / (knoll.sigma * knoll.sigma);
                if (d2 < 16.0)
                    sum += knoll.height * std::exp(-0.5 * d2);
            }
            return sum;
        }

        std::vector<Knoll> placeKnolls(const Recipe &recipe, const Route &route, Random &random)
        {
            const bool rolling = recipe.terrain == TerrainStyle::Rolling;
            const int count = rolling ? 8 : recipe.terrain == TerrainStyle::Gentle ? 5 : 0;
            std::vector<Knoll> knolls;
            for (int i = 0; i < count; ++i)
            {
                Knoll knoll;
                knoll.sigma = rolling ? random.uniform(5.0, 10.0) : random.uniform(3.5, 6.0);
                knoll.height = knoll.sigma * random.uniform(0.75, 1.1);
                const double clearance = recipe.half_width + recipe.shoulder + recipe.blend + 2.5 * knoll.sigma;
                const double side = random.chance(0.5) ? 1.0 : -1.0;
                knoll.centre = besideRoute(route, random.uniform(0.0, route.length),
                                           side * (clearance + random.uniform(0.0, 14.0)));
                knolls.push_back(knoll);
            }
            return knolls;
        }

        std::vector<double> circularMovingAverage(const std::vector<double> &values, int half_window)
        {
            const int n = static_cast<int>(values.size());
            std::vector<double> out(values.size());
            double sum = 0.0;
            for (int k = -half_window; k <= half_window; ++k)
                sum += values[static_cast<std::size_t>(((k % n) + n) % n)];
            for (int i = 0; i < n; ++i)
            {
                out[static_cast<std::size_t>(i)] = sum / (2 * half_window + 1);
                sum += values[static_cast<std::size_t>((i + half_window + 1) % n)] -
                       values[static_cast<std::size_t>(((i - half_window) % n + n) % n)];
            }
            return out;
        }

        void updateFromSegment(RoadFields &fields, const Eigen::Vector2d &a, const Eigen::Vector2d &b, double za,
                               double zb, double sa)
        {
            const NodeGrid &grid = fields.distance;
            const double res = grid.resolution();
            const Eigen::Vector2d ab = b - a;
            const double length2 = std::max(ab.squaredNorm(), 1e-12);
            const double reach = fields.influence;
            const int i0 =
                std::max(0, static_cast<int>(std::floor((std::min(a.x(), b.x()) - reach - grid.x(0)) / res)));
            const int i1 = std::min(grid.nx() - 1,
                                    static_cast<int>(std::ceil((std::max(a.x(), b.x()) + reach - grid.x(0)) / res)));
            const int j0 =
                std::max(0, static_cast<int>(std::floor((std::min(a.y(), b.y()) - reach - grid.y(0)) / res)));
            const int j1 = std::min(grid.ny() - 1,
                                    static_cast<int>(std::ceil((std::max(a.y(), b.y()) + reach - grid.y(0)) / res)));
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i)
                {
                    const Eigen::Vector2d p(grid.x(i), grid.y(j));
                    const double u = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
                    const double d = (p - (a + u * ab)).norm();
                    if (d >= fields.distance.at(i, j))
                        continue;
                    const double cross = ab.x() * (p - a).y() - ab.y() * (p - a).x();
                    fields.distance.at(i, j) = static_cast<float>(d);
                    fields.lateral.at(i, j) = static_cast<float>(cross >= 0.0 ? d : -d);
                    fields.z.at(i, j) = static_cast<float>(za + u * (zb - za));
                    fields.s.at(i, j) = static_cast<float>(sa + u * std::sqrt(length2));
                }
        }

        double flattenPatches(const std::vector<Patch> &patches, double x, double y, double height)
        {
            for (const Patch &patch : patches)
            {
                if (std::isnan(patch.level))
                    continue;
                const double reach = patch.reach(1.4);
                if ((Eigen::Vector2d(x, y) - patch.centre).squaredNorm() > reach * reach)
                    continue;
                const double weight = smoothstep(1.0, 1.4, patch.normalisedRadius(x, y));
                height = patch.level + weight * (height - patch.level);
            }
            return height;
        }
    }  // namespace

    double NaturalTerrain::heightAt(double x, double y) const
    {
        switch (style)
        {
        case TerrainStyle::Flat:
            return plain_height;
        case TerrainStyle::Gentle:
            return gentleHeight(seed, x, y) + knollHeight(knolls, x, y);
        case TerrainStyle::Rolling:
            return rollingHeight(seed, x, y) + knollHeight(knolls, x, y);
        case TerrainStyle::Mountain:
            return mountainHeight(seed, x, y);
        }
        return plain_height;
    }

    NaturalTerrain makeNaturalTerrain(const Recipe &recipe, std::uint64_t seed, const Route &route, Random &random)
    {
        NaturalTerrain terrain;
        terrain.style = recipe.terrain;
        terrain.plain_height = recipe.plain_height;
        terrain.seed = seed;
        terrain.knolls = placeKnolls(recipe, route, random);
        return terrain;
    }

    std::vector<double> roadProfile(const NaturalTerrain &terrain, const Route &route, double window)
    {
        std::vector<double> heights;
        heights.reserve(route.points.size());
        for (const RoutePoint &point : route.points)
            heights.push_back(terrain.heightAt(point.xy.x(), point.xy.y()));
        const int half_window = std::max(1, static_cast<int>(std::lround(window * kRouteSamplesPerMetre)));
        for (int pass = 0; pass < 3; ++pass)
            heights = circularMovingAverage(heights, half_window);
        return heights;
    }

    RoadFields makeRoadFields(const Route &route, const std::vector<double> &profile, const NodeGrid &like,
                              double influence)
    {
        RoadFields fields;
        fields.influence = influence;
        const auto blank = [&like](float fill) {
            return NodeGrid(like.x(0), like.y(0), like.resolution(), like.nx(), like.ny(), fill);
        };
        fields.distance = blank(static_cast<float>(influence));
        fields.lateral = blank(static_cast<float>(influence));
        fields.z = blank(0.0f);
        fields.s = blank(0.0f);
        const std::size_t n = route.points.size();
        for (std::size_t i = 0; i < n; ++i)
        {
            const std::size_t next = (i + 1) % n;
            updateFromSegment(fields, route.points[i].xy, route.points[next].xy, profile[i], profile[next],
                              route.points[i].s);
        }
        return fields;
    }

    double roadCrossSection(const Recipe &recipe, const RoadSample &road)
    {
        const double half = recipe.half_width;
        const double lateral = std::abs(road.lateral);
        double height = road.z - 0.03 * std::min(1.0, (lateral / half) * (lateral / half));
        switch (recipe.road)
        {
        case RoadStyle::Asphalt:
            height += kKerbHeight * smoothstep(half, half + 0.2, lateral);
            break;
        case RoadStyle::DirtTrack:
        case RoadStyle::SnowTrack:
        case RoadStyle::Switching:
        {
            const double rut = (lateral - kRutOffset) / 0.25;
            height -= 0.04 * std::exp(-rut * rut);
            break;
        }
        default:
            break;
        }
        return height;
    }

    NodeGrid makeHeightGrid(const WorldData &world, const NaturalTerrain &terrain)
    {
        const NodeGrid &like = world.road.distance;
        NodeGrid height(like.x(0), like.y(0), like.resolution(), like.nx(), like.ny());
        const Recipe &recipe = world.recipe;
        const double inner = recipe.half_width + recipe.shoulder;
        for (int j = 0; j < height.ny(); ++j)
            for (int i = 0; i < height.nx(); ++i)
            {
                const double x = height.x(i);
                const double y = height.y(j);
                RoadSample road;
                road.distance = world.road.distance.at(i, j);
                road.lateral = world.road.lateral.at(i, j);
                road.z = world.road.z.at(i, j);
                const double natural = terrain.heightAt(x, y);
                const double weight = smoothstep(inner, inner + recipe.blend, road.distance);
                double h = natural;
                if (weight < 1.0)
                    h = roadCrossSection(recipe, road) + weight * (natural - roadCrossSection(recipe, road));
                height.at(i, j) = static_cast<float>(flattenPatches(world.patches, x, y, h));
            }
        return height;
    }

    NodeGrid makeTopGrid(const WorldData &world)
    {
        NodeGrid top = world.height;
        for (int j = 0; j < top.ny(); ++j)
            for (int i = 0; i < top.nx(); ++i)
            {
                const double x = top.x(i);
                const double y = top.y(j);
                top.at(i, j) += static_cast<float>(vegetationHeight(world, groundMaterial(world, x, y), x, y));
            }
        return top;
    }
}  // namespace trav::sim::detail
