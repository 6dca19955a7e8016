#pragma once
/// \file
/// \brief The simulated world: a heightfield terrain with surface materials and vegetation, analytic
/// objects, the route the vehicle drives, the lighting, and the ground truth of traversability.
///
/// The world frame is the drive's odom frame: x east, y north, z up [m] (the true one: with odometry drift,
/// poses.csv departs from it; world_gt.yaml and gt/ are in it). Everything is deterministic per
/// (scenario, seed) and the world holds no mutable state, so one World may be queried from many threads.

#include "trav/sim/Scenario.h"
#include "trav/sim/SurfaceClass.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace trav::sim
{
    namespace detail
    {
        struct WorldData;
    }

    /// \brief Slopes steeper than this are non-traversable [rad] (20 deg; the slope is measured over a
    /// 1 m baseline, see World::slopeAt()).
    constexpr double kMaxTraversableSlope = 20.0 * 3.14159265358979323846 / 180.0;

    /// \brief The height below which an object part obstructs the vehicle [m above the ground]: a tree
    /// canopy whose bottom is higher does not (its trunk does).
    constexpr double kObstructionClearance = 2.5;

    /// \brief The ground truth of one place.
    enum class GroundTruth : std::uint8_t
    {
        Traversable,
        NonTraversable,
        Unknown  ///< outside the world
    };

    /// \brief The axis-aligned extent of the world in x and y [m].
    struct WorldBounds
    {
        double min_x = 0.0;
        double min_y = 0.0;
        double max_x = 0.0;
        double max_y = 0.0;

        bool contains(double x, double y) const
        {
            return x >= min_x && x <= max_x && y >= min_y && y <= max_y;
        }
    };

    /// \brief One sample of the route's centreline.
    struct RoutePoint
    {
        Eigen::Vector2d xy = Eigen::Vector2d::Zero();  ///< position [m]
        double s = 0.0;                                ///< arc length from the first point [m]
        double heading = 0.0;                          ///< direction of travel [rad], counter-clockwise from +x
        double curvature = 0.0;                        ///< signed, left positive [1/m]
    };

    /// \brief The closed path the vehicle drives: the centreline of a road or track that is traversable
    /// at least `half_width` to either side.
    struct Route
    {
        std::vector<RoutePoint> points;  ///< 0.5 m apart; the last connects back to the first
        double length = 0.0;             ///< [m], of the closed loop
        double half_width = 0.0;         ///< traversable corridor to each side of the centreline [m]
        double min_radius = 0.0;         ///< smallest radius of curvature along the centreline [m]

        /// \brief The point nearest to arc length `s` [m] (wrapped onto the loop).
        const RoutePoint &at(double s) const;
    };

    /// \brief Sun and sky, for rendering.
    struct Lighting
    {
        Eigen::Vector3d sun_direction = Eigen::Vector3d(0.3, 0.3, 0.9).normalized();  ///< unit, towards the sun
        Eigen::Vector3f sun_colour = Eigen::Vector3f(1.0f, 0.96f, 0.9f);              ///< linear RGB irradiance
        Eigen::Vector3f ambient_colour = Eigen::Vector3f(0.35f, 0.38f, 0.45f);        ///< linear RGB
        Eigen::Vector3f sky_zenith = Eigen::Vector3f(0.35f, 0.52f, 0.85f);            ///< linear RGB
        Eigen::Vector3f sky_horizon = Eigen::Vector3f(0.75f, 0.82f, 0.92f);           ///< linear RGB
        double haze_distance = 300.0;  ///< distance at which haze reaches 63 % [m]
        double exposure = 1.0;         ///< the scenario's exposure (multiplies radiance)
        /// \brief The vehicle's headlights, modelled as one lamp at the camera shining along its optical
        /// axis: linear RGB irradiance on a surface facing it 1 m away on the axis (falls off as 1 / d^2);
        /// zero: off.
        Eigen::Vector3f headlight_colour = Eigen::Vector3f::Zero();
        double headlight_half_angle_deg = 35.0;  ///< the beam's half angle [deg]: irradiance 0 beyond it
        /// \brief Multiplies the camera's sensor noise: a dark scene is shot at a high gain (>= 1).
        double noise_gain = 1.0;
    };

    /// \brief When a drive takes place: the camera sees the same world under another light.
    enum class TimeOfDay
    {
        Day,   ///< the scenario's own lighting
        Dusk,  ///< the sun 3 deg above the horizon, orange and dim; a brighter exposure, more noise
        Night  ///< moonlight and the vehicle's headlights only; a high gain, much more noise
    };

    /// \brief "day", "dusk", "night".
    const char *toString(TimeOfDay time);
    /// \brief The time spelled `text` (as toString() writes it). \throws InputError naming the text otherwise.
    TimeOfDay parseTimeOfDay(const std::string &text);
    /// \brief The lighting of a scenario whose daylight is `day`, at `time` (the sun keeps its azimuth).
    Lighting lightingAt(const Lighting &day, TimeOfDay time);

    /// \brief The shapes of objects.
    enum class ObjectShape : std::uint8_t
    {
        Cylinder,   ///< vertical; `half_extents` = (radius, radius, half height)
        Ellipsoid,  ///< `half_extents` = semi-axes along its own x, y and z
        Box         ///< `half_extents` = half edge lengths along its own x, y and z
    };

    /// \brief An object of the world: a primitive rotated by `yaw` about the vertical through `centre`.
    struct WorldObject
    {
        ObjectShape shape = ObjectShape::Box;
        SurfaceClass surface = SurfaceClass::Rock;
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();        ///< [m], world frame
        Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();  ///< [m], > 0
        double yaw = 0.0;                                        ///< [rad]
        /// \brief Colour variant in [0, 1] (e.g. a gravel-coloured rock, a brick or concrete building).
        float tint = 0.5f;
    };

    /// \brief Where a ray hits the world.
    struct RayHit
    {
        double distance = 0.0;                              ///< along the unit direction [m]
        Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< [m], world frame
        Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, world frame, facing the ray
        SurfaceClass surface = SurfaceClass::Dirt;          ///< material or object class hit
        bool object = false;                                ///< whether an object (not the ground) was hit
        /// \brief Albedo, linear RGB in [0, 1], with the material's texture (only when asked for).
        Eigen::Vector3f colour = Eigen::Vector3f::Zero();
    };

    /// \brief Options of World::raycast().
    struct RaycastOptions
    {
        /// \brief Seeds the ray's random penetration of vegetation (LiDAR rays pass partly through tall
        /// grass): the same seed gives the same hit.
        std::uint64_t seed = 0;
        bool colour = true;  ///< compute RayHit::colour (the LiDAR does not need it)
    };

    /// \brief A generated world (cheap to copy: the data is shared and immutable).
    class World
    {
    public:
        /// \brief The extent of the terrain; queries outside it are Unknown / miss.
        const WorldBounds &bounds() const;
        Scenario scenario() const;
        unsigned seed() const;
        const Route &route() const;
        const Lighting &lighting() const;
        /// \brief The same world (sharing its data) under another light.
        World withLighting(const Lighting &lighting) const;
        /// \brief Every object of the world.
        const std::vector<WorldObject> &objects() const;

        /// \brief Ground height [m] at (x, y) [m] (the water surface over ponds); clamped at the edge.
        double heightAt(double x, double y) const;
        /// \brief Height of the vegetation (short or tall grass) above the ground [m], 0 elsewhere.
        double vegetationHeightAt(double x, double y) const;
        /// \brief The ground material at (x, y) (objects are not considered).
        SurfaceClass materialAt(double x, double y) const;
        /// \brief Terrain slope [rad]: atan of the height gradient, by central differences 0.5 m either side.
        double slopeAt(double x, double y) const;
        /// \brief The ground normal (unit, z > 0) by the same differences as slopeAt().
        Eigen::Vector3d normalAt(double x, double y) const;

        /// \brief The ground truth at (x, y): Unknown outside bounds(); NonTraversable inside the footprint
        /// of an obstructing non-traversable object (the object's cross-section below
        /// kObstructionClearance, thin objects widened to 0.15 m from their axis), on a non-traversable
        /// material, or where slopeAt() > kMaxTraversableSlope; else Traversable.
        GroundTruth groundTruthAt(double x, double y) const;
        /// \brief groundTruthAt() == Traversable.
        bool isTraversable(double x, double y) const;

        /// \brief The first surface along the ray `origin + t * direction`, 0 <= t <= max_range [m]
        /// (`direction` need not be unit; distance is along the unit direction): the terrain (ray marching
        /// with bisection), the vegetation layer (entered with a random free path, see RaycastOptions), and
        /// the objects (analytic, through a uniform grid). std::nullopt for a miss (sky, off the world).
        std::optional<RayHit> raycast(const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double max_range,
                                      const RaycastOptions &options = {}) const;

        /// \brief For the implementation: makeWorld() and makeFlatWorld() build worlds.
        explicit World(std::shared_ptr<const detail::WorldData> data);

    private:
        std::shared_ptr<const detail::WorldData> data_;
        Lighting lighting_;  ///< the data's, unless withLighting() changed it
    };

    /// \brief Generates the world of `scenario` for `seed` (~240 m x 240 m, a closed route of ~400 m).
    World makeWorld(Scenario scenario, unsigned seed);

    /// \brief A flat world for tests: a square of `half_size` around the origin at `height`, one material,
    /// no vegetation, the given objects; its route is a circle of `route_radius` around the origin.
    struct FlatWorldSpec
    {
        double half_size = 60.0;                      ///< [m], > 0
        double height = 0.0;                          ///< [m]
        SurfaceClass ground = SurfaceClass::Asphalt;  ///< a ground material (not an object class)
        std::vector<WorldObject> objects;
        double route_radius = 30.0;     ///< [m], > 0, < half_size
        double route_half_width = 3.0;  ///< [m], > 0
        Lighting lighting;

        /// \brief Empty when valid, else what is wrong (names the field).
        std::string validate() const;
    };

    /// \brief The world of `spec`. \throws InputError when the spec is invalid.
    World makeFlatWorld(const FlatWorldSpec &spec);
}  // namespace trav::sim
