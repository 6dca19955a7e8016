#include "Recipes.h"

#include "Units.h"
#include <cmath>

namespace trav::sim::detail
{
    namespace
    {

        Eigen::Vector3d sunDirection(double azimuth_deg, double elevation_deg)
        {
            const double azimuth = azimuth_deg * kDegree;
            const double elevation = elevation_deg * kDegree;
            return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                    std::sin(elevation)};
        }

        Recipe pavedRecipe()
        {
            Recipe recipe;
            recipe.terrain = TerrainStyle::Gentle;
            recipe.road = RoadStyle::Asphalt;
            recipe.ground = GroundStyle::Urban;
            recipe.half_width = 3.5;
            recipe.shoulder = 2.2;
            recipe.blend = 6.0;
            recipe.route_wobble = 0.15;
            recipe.tall_grass_threshold = 0.32;
            recipe.tall_grass_max = 1.0;
            return recipe;
        }

        Recipe mountainRecipe()
        {
            Recipe recipe;
            recipe.terrain = TerrainStyle::Mountain;
            recipe.road = RoadStyle::MountainGravel;
            recipe.ground = GroundStyle::Mountain;
            recipe.half_width = 2.75;
            recipe.shoulder = 0.7;
            recipe.blend = 3.0;
            recipe.route_radius = 64.0;
            recipe.route_wobble = 0.05;
            recipe.tall_grass_threshold = 0.3;
            return recipe;
        }

        Recipe offroadRecipe(bool winter)
        {
            Recipe recipe;
            recipe.terrain = TerrainStyle::Rolling;
            recipe.road = winter ? RoadStyle::SnowTrack : RoadStyle::DirtTrack;
            recipe.ground = winter ? GroundStyle::Snow : GroundStyle::Meadow;
            recipe.winter = winter;
            recipe.half_width = 2.1;
            recipe.shoulder = 1.0;
            recipe.blend = 5.0;
            recipe.route_wobble = 0.2;
            recipe.tall_grass_threshold = winter ? 0.22 : 0.12;
            recipe.tall_grass_min = winter ? 0.5 : 0.6;
            recipe.tall_grass_max = winter ? 1.0 : 1.2;
            return recipe;
        }

        Recipe switchRecipe()
        {
            Recipe recipe = offroadRecipe(false);
            recipe.road = RoadStyle::Switching;
            recipe.ground = GroundStyle::Mixed;
            recipe.half_width = 2.5;
            recipe.tall_grass_threshold = 0.18;
            return recipe;
        }

        Lighting summerLighting(double azimuth, double elevation)
        {
            Lighting lighting;
            lighting.sun_direction = sunDirection(azimuth, elevation);
            lighting.sun_colour = Eigen::Vector3f(1.30f, 1.24f, 1.14f);
            lighting.ambient_colour = Eigen::Vector3f(0.30f, 0.34f, 0.42f);
            lighting.sky_zenith = Eigen::Vector3f(0.22f, 0.38f, 0.80f);
            lighting.sky_horizon = Eigen::Vector3f(0.70f, 0.78f, 0.90f);
            lighting.haze_distance = 350.0;
            lighting.exposure = 1.0;
            return lighting;
        }

        Lighting winterLighting()
        {
            Lighting lighting;
            lighting.sun_direction = sunDirection(195.0, 12.0);
            lighting.sun_colour = Eigen::Vector3f(1.05f, 0.88f, 0.70f);
            lighting.ambient_colour = Eigen::Vector3f(0.46f, 0.50f, 0.58f);
            lighting.sky_zenith = Eigen::Vector3f(0.48f, 0.56f, 0.72f);
            lighting.sky_horizon = Eigen::Vector3f(0.86f, 0.84f, 0.82f);
            lighting.haze_distance = 220.0;
            lighting.exposure = 0.9;
            return lighting;
        }
    }  // namespace

    Recipe recipeFor(Scenario scenario)
    {
        switch (scenario)
        {
        case Scenario::Paved:
            return pavedRecipe();
        case Scenario::MountainRoad:
            return mountainRecipe();
        case Scenario::OffroadSummer:
            return offroadRecipe(false);
        case Scenario::OffroadWinter:
            return offroadRecipe(true);
        case Scenario::MaterialSwitch:
            return switchRecipe();
        }
        return offroadRecipe(false);
    }

    Lighting lightingFor(Scenario scenario)
    {
        switch (scenario)
        {
        case Scenario::Paved:
            return summerLighting(135.0, 40.0);
        case Scenario::MountainRoad:
            return summerLighting(210.0, 35.0);
        case Scenario::OffroadSummer:
            return summerLighting(160.0, 55.0);
        case Scenario::OffroadWinter:
            return winterLighting();
        case Scenario::MaterialSwitch:
            return summerLighting(120.0, 30.0);
        }
        return summerLighting(160.0, 55.0);
    }
}  // namespace trav::sim::detail
