#pragma once
/// \file
/// \brief The parameters and lighting of each scenario (private).

#include "WorldData.h"

namespace trav::sim::detail
{
    /// \brief The recipe of `scenario` (terrain, road, ground and vegetation styles, road geometry).
    Recipe recipeFor(Scenario scenario);
    /// \brief The sun, sky and exposure of `scenario`.
    Lighting lightingFor(Scenario scenario);
}  // namespace trav::sim::detail
