#pragma once
/// \file
/// \brief The simulator's scenarios, after the method paper's evaluation table (paved, mountain road,
/// spring/summer and winter off-road) plus one for online adaptation (the road surface changes along the
/// route).

#include <array>
#include <string>

namespace trav::sim
{
    /// \brief What kind of world makeWorld() generates.
    enum class Scenario
    {
        Paved,          ///< asphalt roads with kerbs and sidewalks, buildings, walls, fences, grass verges
        MountainRoad,   ///< a gravel / dirt road cut into a steep mountainside, rocks, drop-offs
        OffroadSummer,  ///< dirt tracks, short and tall grass, bushes, trees, mud, ponds
        OffroadWinter,  ///< snow over the same kind of terrain, low sun, brown vegetation, ice
        MaterialSwitch  ///< the road surface changes along the route: asphalt -> gravel -> dirt -> snow
    };

    /// \brief Every scenario, in declaration order.
    constexpr std::array<Scenario, 5> kAllScenarios = {Scenario::Paved, Scenario::MountainRoad, Scenario::OffroadSummer,
                                                       Scenario::OffroadWinter, Scenario::MaterialSwitch};

    /// \brief The command-line spelling: "paved", "mountain-road", "offroad-summer", "offroad-winter",
    /// "material-switch".
    const char *toString(Scenario scenario);

    /// \brief The scenario spelled `text` (exactly as toString() writes it).
    /// \throws InputError "scenario: unknown 'text' (one of: paved, ...)" for any other text.
    Scenario parseScenario(const std::string &text);
}  // namespace trav::sim
