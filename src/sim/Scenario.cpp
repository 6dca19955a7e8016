#include "trav/sim/Scenario.h"

#include "trav/core/Error.h"

namespace trav::sim
{
    const char *toString(Scenario scenario)
    {
        switch (scenario)
        {
        case Scenario::Paved:
            return "paved";
        case Scenario::MountainRoad:
            return "mountain-road";
        case Scenario::OffroadSummer:
            return "offroad-summer";
        case Scenario::OffroadWinter:
            return "offroad-winter";
        case Scenario::MaterialSwitch:
            return "material-switch";
        }
        return "unknown";
    }

    Scenario parseScenario(const std::string &text)
    {
        std::string names;
        for (const Scenario scenario : kAllScenarios)
        {
            if (text == toString(scenario))
                return scenario;
            names += std::string(names.empty() ? "" : ", ") + toString(scenario);
        }
        throw InputError("scenario: unknown '" + text + "' (one of: " + names + ")");
    }
}  // namespace trav::sim
