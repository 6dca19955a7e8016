#pragma once
/// \file
/// \brief Portable randomness for the simulator: integer hashing, lattice value noise, fractal sums, and a
/// random source on std::mt19937 with its own (portable) uniform and normal draws.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace trav::sim::detail
{
    /// \brief The splitmix64 finaliser: a well-mixed 64-bit function of x.
    inline std::uint64_t mix64(std::uint64_t x)
    {
        x += 0x9E3779B97F4A7C15ull;
        x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
        x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
        return x ^ (x >> 31);
    }

    /// \brief A hash of a seed and two integers.
    inline std::uint64_t hash3(std::uint64_t seed, std::int64_t a, std::int64_t b)
    {
        return mix64(seed ^ mix64(static_cast<std::uint64_t>(a) * 0x632BE59BD9B4E019ull +
                                  static_cast<std::uint64_t>(b) * 0x85157AF5ull));
    }

    /// \brief A seed for a named stream derived from a base seed.
    inline std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream)
    {
        return mix64(seed * 0xD1B54A32D192ED03ull + mix64(stream));
    }

    /// \brief A 64-bit hash as a double in [0, 1).
    inline double unitFromHash(std::uint64_t h)
    {
        return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
    }

    /// \brief Value noise in [-1, 1]: random values at integer lattice points, quintic interpolation.
    inline double valueNoise(std::uint64_t seed, double x, double y)
    {
        const double fx = std::floor(x);
        const double fy = std::floor(y);
        const auto ix = static_cast<std::int64_t>(fx);
        const auto iy = static_cast<std::int64_t>(fy);
        const double tx = x - fx;
        const double ty = y - fy;
        const double ux = tx * tx * tx * (tx * (tx * 6.0 - 15.0) + 10.0);
        const double uy = ty * ty * ty * (ty * (ty * 6.0 - 15.0) + 10.0);
        const auto corner = [seed](std::int64_t i, std::int64_t j) {
            return unitFromHash(mix64(seed ^ (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull +
                                              static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full)));
        };
        const double bottom = corner(ix, iy) + ux * (corner(ix + 1, iy) - corner(ix, iy));
        const double top = corner(ix, iy + 1) + ux * (corner(ix + 1, iy + 1) - corner(ix, iy + 1));
        return 2.0 * (bottom + uy * (top - bottom)) - 1.0;
    }

    /// \brief Fractal sum of `octaves` value noises at doubling frequency and halving amplitude, feature
    /// size `scale` [m], normalised to about [-1, 1].
    inline double fbm(std::uint64_t seed, double x, double y, double scale, int octaves)
    {
        double sum = 0.0;
        double amplitude = 1.0;
        double norm = 0.0;
        double frequency = 1.0 / scale;
        for (int octave = 0; octave < octaves; ++octave)
        {
            sum += amplitude * valueNoise(seed + static_cast<std::uint64_t>(octave) * 0x9E37ull,
                                          x * frequency + 17.3 * octave, y * frequency - 9.1 * octave);
            norm += amplitude;
            amplitude *= 0.5;
            frequency *= 2.0;
        }
        return sum / norm;
    }

    /// \brief Hermite smoothstep of x between edge0 and edge1, in [0, 1].
    inline double smoothstep(double edge0, double edge1, double x)
    {
        const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
        return t * t * (3.0 - 2.0 * t);
    }

    /// \brief A deterministic random source: std::mt19937 (portable) with its own uniform and normal draws
    /// (the standard distributions are not portable across libraries).
    class Random
    {
    public:
        explicit Random(std::uint64_t seed)
          : engine_(static_cast<std::mt19937::result_type>(mix64(seed) & 0xFFFFFFFFull))
        {
        }

        /// \brief Uniform in [0, 1), 53 bits.
        double uniform()
        {
            const std::uint64_t high = engine_() >> 5;
            const std::uint64_t low = engine_() >> 6;
            return static_cast<double>(high * 67108864ull + low) * (1.0 / 9007199254740992.0);
        }
        /// \brief Uniform in [low, high).
        double uniform(double low, double high)
        {
            return low + (high - low) * uniform();
        }
        /// \brief An integer in [0, count), count > 0.
        int index(int count)
        {
            return std::min(count - 1, static_cast<int>(uniform() * count));
        }
        /// \brief True with probability p.
        bool chance(double p)
        {
            return uniform() < p;
        }
        /// \brief Standard normal (Box-Muller).
        double normal()
        {
            const double u1 = 1.0 - uniform();
            const double u2 = uniform();
            return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
        }

    private:
        std::mt19937 engine_;
    };
}  // namespace trav::sim::detail
