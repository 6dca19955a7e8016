/// \file
/// \brief trav_make_maps: writes the bundled off-road test maps (trav recorded maps) deterministically.
///
/// Usage: `trav_make_maps <output folder> [offroad_300|offroad_large]...` (no names: both maps).
/// Every random choice comes from std::mt19937 (whose output sequence the C++ standard fixes) and a
/// hash-based value noise, so the same build writes the same maps on every platform.

#include "trav/core/Error.h"
#include "trav/core/TraversabilityMap.h"
#include "trav/io/RecordedMapIO.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

namespace
{
    using trav::CellIndex;
    using trav::GridGeometry;
    using trav::TraversabilityMap;
    using Vec2 = Eigen::Vector2d;

    constexpr double kPi = 3.14159265358979323846;

    /// What goes into one map.
    struct OffroadSpec
    {
        std::string name;
        int cells = 300;          ///< cells per side
        double resolution = 0.2;  ///< [m]
        std::uint32_t seed = 1;
        int roads = 1;  ///< winding roads: the first runs west-east, the second south-north
        int trees = 60;
        int rocks = 40;
        int boulder_clusters = 3;
        int fences = 1;
        int ponds = 1;
        double pond_radius = 5.0;        ///< [m]
        double unobserved_radius = 4.0;  ///< [m]
        int unobserved_regions = 1;
    };

    /// Uniform in [lo, hi) from a generator whose sequence the standard fixes (unlike the distributions).
    double uniform(std::mt19937 &random, double lo, double hi)
    {
        return lo + (hi - lo) * (static_cast<double>(random()) / 4294967296.0);
    }

    /// A hash of a lattice point to [0, 1).
    double latticeValue(int ix, int iy, std::uint32_t seed)
    {
        std::uint32_t h = seed * 0x9E3779B9U ^ static_cast<std::uint32_t>(ix) * 0x85EBCA6BU ^
                          static_cast<std::uint32_t>(iy) * 0xC2B2AE35U;
        h ^= h >> 16;
        h *= 0x7FEB352DU;
        h ^= h >> 15;
        h *= 0x846CA68BU;
        h ^= h >> 16;
        return static_cast<double>(h) / 4294967296.0;
    }

    /// Smooth value noise in [0, 1) with features of about `scale` [m].
    double valueNoise(const Vec2 &p, double scale, std::uint32_t seed)
    {
        const double u = p.x() / scale;
        const double v = p.y() / scale;
        const int ix = static_cast<int>(std::floor(u));
        const int iy = static_cast<int>(std::floor(v));
        const auto smooth = [](double t) { return t * t * (3.0 - 2.0 * t); };
        const double fx = smooth(u - ix);
        const double fy = smooth(v - iy);
        const double bottom = latticeValue(ix, iy, seed) * (1 - fx) + latticeValue(ix + 1, iy, seed) * fx;
        const double top = latticeValue(ix, iy + 1, seed) * (1 - fx) + latticeValue(ix + 1, iy + 1, seed) * fx;
        return bottom * (1 - fy) + top * fy;
    }

    /// Two octaves of value noise, in [0, 1).
    double smoothNoise(const Vec2 &p, double scale, std::uint32_t seed)
    {
        return (2.0 * valueNoise(p, scale, seed) + valueNoise(p, scale / 2.0, seed + 101)) / 3.0;
    }

    float quantised(double p, double step)
    {
        return static_cast<float>(std::clamp(std::round(p / step) * step, 0.0, 1.0));
    }

    /// The map being built, with the distance of every cell to the nearest road centreline [m].
    struct Canvas
    {
        const OffroadSpec &spec;
        TraversabilityMap map;
        Eigen::ArrayXXd road_distance;

        explicit Canvas(const OffroadSpec &s)
          : spec(s)
          , map(GridGeometry(s.resolution, Vec2::Zero(), s.cells, s.cells))
          , road_distance(Eigen::ArrayXXd::Constant(s.cells, s.cells, 1e9))
        {
        }
        double side() const
        {
            return spec.cells * spec.resolution;
        }
        Vec2 centre(int x, int y) const
        {
            return map.geometry().cellCenter({x, y});
        }
        /// Calls f(x, y) for every cell whose centre lies within `radius` of `point`.
        template <typename F>
        void forCellsNear(const Vec2 &point, double radius, F f) const
        {
            const CellIndex lo = map.geometry().cellOf(point - Vec2::Constant(radius));
            const CellIndex hi = map.geometry().cellOf(point + Vec2::Constant(radius));
            for (int y = std::max(lo.y, 0); y <= std::min(hi.y, spec.cells - 1); ++y)
                for (int x = std::max(lo.x, 0); x <= std::min(hi.x, spec.cells - 1); ++x)
                    if ((centre(x, y) - point).norm() <= radius)
                        f(x, y);
        }
        double roadDistanceAt(const Vec2 &point) const
        {
            const CellIndex cell = map.geometry().cellOf(point);
            if (!map.geometry().contains(cell))
                return 1e9;
            return road_distance(cell.x, cell.y);
        }
    };

    constexpr double kRoadHalfWidth = 1.8;  // [m]
    constexpr double kShoulder = 0.8;       // [m] beyond the road's edge
    constexpr double kRoadReach = kRoadHalfWidth + kShoulder;
    constexpr double kRoadFieldReach = 16.0;  // [m] the distance field is exact up to here, "far" beyond

    /// Grass everywhere (p 0.6-0.8), with rough patches (p 0.2-0.4) where a coarse noise is high.
    void paintGround(Canvas &c)
    {
        const std::uint32_t seed = c.spec.seed;
        for (int y = 0; y < c.spec.cells; ++y)
            for (int x = 0; x < c.spec.cells; ++x)
            {
                const Vec2 p = c.centre(x, y);
                double probability = 0.6 + 0.2 * smoothNoise(p, 9.0, seed + 1);
                if (smoothNoise(p, 14.0, seed + 2) > 0.66)
                    probability = 0.2 + 0.2 * valueNoise(p, 6.0, seed + 3);
                c.map.setObserved({x, y}, quantised(probability, 0.01));
            }
    }

    /// The centreline of road `index` at parameter t in [0, 1] (crossing the whole map).
    Vec2 roadPoint(const Canvas &c, int index, double t, const std::vector<double> &shape)
    {
        const double side = c.side();
        const double along = -0.05 * side + 1.1 * side * t;
        const double across = side * (0.5 + shape[0] * std::sin(2 * kPi * (shape[1] * t + shape[2])) +
                                      shape[3] * std::sin(2 * kPi * (shape[4] * t + shape[5])));
        return index % 2 == 0 ? Vec2(along, across) : Vec2(across, along);
    }

    /// Stamps the road's distance field along densely sampled centreline points.
    void traceRoad(Canvas &c, int index, std::mt19937 &random)
    {
        const std::vector<double> shape = {uniform(random, 0.12, 0.18), uniform(random, 0.8, 1.3),
                                           uniform(random, 0.0, 1.0),   uniform(random, 0.03, 0.06),
                                           uniform(random, 2.0, 3.5),   uniform(random, 0.0, 1.0)};
        const double step = c.spec.resolution / 2.0;
        const int samples = static_cast<int>(std::ceil(1.6 * c.side() / step));
        for (int i = 0; i <= samples; ++i)
        {
            const Vec2 point = roadPoint(c, index, static_cast<double>(i) / samples, shape);
            c.forCellsNear(point, kRoadFieldReach, [&](int x, int y) {
                c.road_distance(x, y) = std::min(c.road_distance(x, y), (c.centre(x, y) - point).norm());
            });
        }
    }

    /// Dirt road (p about 0.95) and a shoulder (p 0.85) where the distance field says so.
    void paintRoads(Canvas &c)
    {
        for (int y = 0; y < c.spec.cells; ++y)
            for (int x = 0; x < c.spec.cells; ++x)
            {
                const double d = c.road_distance(x, y);
                if (d <= kRoadHalfWidth)
                    c.map.setObserved({x, y},
                                      quantised(0.94 + 0.02 * valueNoise(c.centre(x, y), 4.0, c.spec.seed + 4), 0.01));
                else if (d <= kRoadReach)
                    c.map.setObserved({x, y}, 0.85F);
            }
    }

    /// A random point at least `clearance` [m] off every road and `margin` [m] inside the map.
    Vec2 placeOffRoad(const Canvas &c, std::mt19937 &random, double clearance, double margin)
    {
        for (int attempt = 0; attempt < 1000; ++attempt)
        {
            const Vec2 p(uniform(random, margin, c.side() - margin), uniform(random, margin, c.side() - margin));
            if (c.roadDistanceAt(p) > clearance)
                return p;
        }
        throw trav::InputError("map generator: no room off the roads for an obstacle");
    }

    void stampLethalDisc(Canvas &c, const Vec2 &centre, double radius)
    {
        c.forCellsNear(centre, radius, [&](int x, int y) {
            if (c.road_distance(x, y) > kRoadReach)
                c.map.setObserved({x, y}, 0.0F, true);
        });
    }

    /// A pond: an irregular lethal blob with a muddy bank (p 0.3).
    void addPond(Canvas &c, std::mt19937 &random)
    {
        const double radius = c.spec.pond_radius;
        const Vec2 centre = placeOffRoad(c, random, kRoadReach + 1.5 * radius + 1.5, 1.5 * radius);
        const std::uint32_t seed = static_cast<std::uint32_t>(random());
        c.forCellsNear(centre, 1.6 * radius + 1.0, [&](int x, int y) {
            const Vec2 p = c.centre(x, y);
            const double wobble = 0.6 * (valueNoise(p, radius / 1.5, seed) - 0.5);
            const double reach = (p - centre).norm() / radius + wobble;
            if (reach < 1.0)
                c.map.setObserved({x, y}, 0.0F, true);
            else if (reach < 1.0 + 1.0 / radius)
                c.map.setObserved({x, y}, 0.3F);
        });
    }

    void addScatteredDiscs(Canvas &c, std::mt19937 &random, int count, double min_radius, double max_radius)
    {
        for (int i = 0; i < count; ++i)
        {
            const double radius = uniform(random, min_radius, max_radius);
            stampLethalDisc(c, placeOffRoad(c, random, kRoadReach + radius + 0.5, 1.0), radius);
        }
    }

    void addBoulderCluster(Canvas &c, std::mt19937 &random)
    {
        const Vec2 centre = placeOffRoad(c, random, kRoadReach + 4.5, 5.0);
        const int boulders = 5 + static_cast<int>(random() % 5);
        for (int i = 0; i < boulders; ++i)
        {
            const double angle = uniform(random, 0.0, 2 * kPi);
            const double distance = uniform(random, 0.0, 3.0);
            stampLethalDisc(c, centre + distance * Vec2(std::cos(angle), std::sin(angle)), uniform(random, 0.3, 0.9));
        }
    }

    /// A straight fence, one cell thick, that keeps clear of the roads.
    void addFence(Canvas &c, std::mt19937 &random)
    {
        for (int attempt = 0; attempt < 200; ++attempt)
        {
            const double length = uniform(random, 10.0, 18.0);
            const Vec2 start = placeOffRoad(c, random, kRoadReach + 1.0, 2.0);
            const double angle = uniform(random, 0.0, kPi);
            const Vec2 end = start + length * Vec2(std::cos(angle), std::sin(angle));
            const int samples = static_cast<int>(length / (c.spec.resolution / 4.0));
            bool clear = true;
            for (int i = 0; i <= samples && clear; ++i)
            {
                const Vec2 p = start + (end - start) * (static_cast<double>(i) / samples);
                clear = c.map.geometry().contains(p) && c.roadDistanceAt(p) > kRoadReach + 1.0;
            }
            if (!clear)
                continue;
            for (int i = 0; i <= samples; ++i)
                stampLethalDisc(c, start + (end - start) * (static_cast<double>(i) / samples),
                                0.75 * c.spec.resolution);
            return;
        }
        throw trav::InputError("map generator: no room for a fence");
    }

    void addUnobservedRegion(Canvas &c, std::mt19937 &random)
    {
        const double radius = c.spec.unobserved_radius;
        const Vec2 centre = placeOffRoad(c, random, kRoadReach + radius + 1.0, radius);
        const std::uint32_t seed = static_cast<std::uint32_t>(random());
        c.forCellsNear(centre, 1.3 * radius, [&](int x, int y) {
            const Vec2 p = c.centre(x, y);
            if ((p - centre).norm() / radius + 0.4 * (valueNoise(p, radius / 2.0, seed) - 0.5) < 1.0)
                c.map.setUnobserved({x, y});
        });
    }

    TraversabilityMap buildMap(const OffroadSpec &spec)
    {
        Canvas canvas(spec);
        std::mt19937 random(spec.seed);
        paintGround(canvas);
        for (int i = 0; i < spec.roads; ++i)
            traceRoad(canvas, i, random);
        paintRoads(canvas);
        for (int i = 0; i < spec.ponds; ++i)
            addPond(canvas, random);
        addScatteredDiscs(canvas, random, spec.trees, 0.3, 0.6);
        addScatteredDiscs(canvas, random, spec.rocks, 0.2, 0.5);
        for (int i = 0; i < spec.boulder_clusters; ++i)
            addBoulderCluster(canvas, random);
        for (int i = 0; i < spec.fences; ++i)
            addFence(canvas, random);
        for (int i = 0; i < spec.unobserved_regions; ++i)
            addUnobservedRegion(canvas, random);
        return canvas.map;
    }

    std::vector<OffroadSpec> bundledSpecs()
    {
        OffroadSpec small;
        small.name = "offroad_300";
        small.seed = 300;
        OffroadSpec large;
        large.name = "offroad_large";
        large.cells = 1000;
        large.seed = 1000;
        large.roads = 2;
        large.trees = 600;
        large.rocks = 400;
        large.boulder_clusters = 25;
        large.fences = 8;
        large.ponds = 4;
        large.pond_radius = 7.0;
        large.unobserved_regions = 4;
        large.unobserved_radius = 6.0;
        return {small, large};
    }

    void report(const std::string &yaml)
    {
        const std::filesystem::path folder = std::filesystem::path(yaml).parent_path();
        const std::string stem = std::filesystem::path(yaml).stem().string();
        for (const auto &entry : std::filesystem::directory_iterator(folder))
        {
            const std::string name = entry.path().filename().string();
            if (name.rfind(stem + ".", 0) == 0 || name.rfind(stem + "_", 0) == 0)
                std::cout << "  " << name << ": " << std::filesystem::file_size(entry.path()) << " bytes\n";
        }
    }
}  // namespace

int main(int argc, char **argv)
{
    if (argc < 2)
    {
        std::cerr << "usage: trav_make_maps <output folder> [offroad_300|offroad_large]...\n";
        return 2;
    }
    try
    {
        const std::vector<std::string> wanted(argv + 2, argv + argc);
        trav::io::RecordedMapSave options;
        options.trinary_png = true;  // a PGM of the large map would be 1 MB
        for (const OffroadSpec &spec : bundledSpecs())
        {
            if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), spec.name) == wanted.end())
                continue;
            const std::string yaml = (std::filesystem::path(argv[1]) / (spec.name + ".yaml")).string();
            trav::io::saveRecordedMap(buildMap(spec), yaml, options);
            std::cout << "wrote " << yaml << "\n";
            report(yaml);
        }
    }
    catch (const trav::InputError &e)
    {
        std::cerr << "trav_make_maps: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
