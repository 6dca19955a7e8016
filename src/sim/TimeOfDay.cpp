#include "Units.h"

#include "trav/core/Error.h"
#include "trav/sim/World.h"

#include <cmath>

namespace trav::sim
{
    namespace
    {
        using detail::kDegree;

        /// The daylight's sun turned down to `elevation_deg` above the horizon, same azimuth.
        Eigen::Vector3d sunAtElevation(const Eigen::Vector3d &day_sun, double elevation_deg)
        {
            const double azimuth = std::atan2(day_sun.y(), day_sun.x());
            const double elevation = elevation_deg * kDegree;
            return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                    std::sin(elevation)};
        }
    }  // namespace

    const char *toString(TimeOfDay time)
    {
        switch (time)
        {
            case TimeOfDay::Day:
                return "day";
            case TimeOfDay::Dusk:
                return "dusk";
            case TimeOfDay::Night:
                return "night";
        }
        return "unknown";
    }

    TimeOfDay parseTimeOfDay(const std::string &text)
    {
        for (const TimeOfDay time : {TimeOfDay::Day, TimeOfDay::Dusk, TimeOfDay::Night})
            if (text == toString(time))
                return time;
        throw InputError("time of day: unknown '" + text + "' (one of: day, dusk, night)");
    }

    Lighting lightingAt(const Lighting &day, TimeOfDay time)
    {
        Lighting lighting = day;
        switch (time)
        {
            case TimeOfDay::Day:
                break;
            case TimeOfDay::Dusk:
                lighting.sun_direction = sunAtElevation(day.sun_direction, 3.0);
                lighting.sun_colour = Eigen::Vector3f(0.60f, 0.36f, 0.18f);
                lighting.ambient_colour = Eigen::Vector3f(0.10f, 0.10f, 0.16f);
                lighting.sky_zenith = Eigen::Vector3f(0.10f, 0.13f, 0.30f);
                lighting.sky_horizon = Eigen::Vector3f(0.55f, 0.36f, 0.26f);
                lighting.haze_distance = 0.8 * day.haze_distance;
                lighting.exposure = 2.0 * day.exposure;  // the camera opens up
                lighting.noise_gain = 1.5;
                break;
            case TimeOfDay::Night:
                // A half moon high up, a starless sky, and headlights that light ~20 m of the track.
                lighting.sun_direction = sunAtElevation(day.sun_direction, 40.0);
                lighting.sun_colour = Eigen::Vector3f(0.004f, 0.0045f, 0.006f);
                lighting.ambient_colour = Eigen::Vector3f(0.0012f, 0.0014f, 0.002f);
                lighting.sky_zenith = Eigen::Vector3f(0.0002f, 0.0003f, 0.0005f);
                lighting.sky_horizon = Eigen::Vector3f(0.0006f, 0.0007f, 0.0009f);
                lighting.haze_distance = day.haze_distance;
                lighting.headlight_colour = Eigen::Vector3f(15.0f, 14.5f, 13.0f);
                lighting.headlight_half_angle_deg = 35.0;
                lighting.exposure = 5.0;
                lighting.noise_gain = 3.0;
                break;
        }
        return lighting;
    }
}  // namespace trav::sim
