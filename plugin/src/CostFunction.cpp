#include "trav/plugin/CostFunction.h"

#include "trav/core/Error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace trav::plugin
{
    std::string CostFunctionOptions::validate() const
    {
        std::ostringstream why;
        if (!std::isfinite(weight) || weight < 0.0)
            why << "weight: must be finite and >= 0, got " << weight;
        else if (!(min_probability > 0.0 && min_probability < 1.0))
            why << "min_probability: must lie in (0, 1), got " << min_probability;
        return why.str();
    }

    double stateCostOf(double probability, const CostFunctionOptions &options)
    {
        const double p = std::clamp(std::isfinite(probability) ? probability : 0.0, 0.0, 1.0);
        switch (options.model)
        {
            case CostModel::NegativeLog:
                return 1.0 - options.weight * std::log(std::max(p, options.min_probability));
            case CostModel::Linear:
            default:
                return 1.0 + options.weight * (1.0 - p);
        }
    }

    CostModel parseCostModel(const std::string &name)
    {
        if (name == "linear")
            return CostModel::Linear;
        if (name == "neglog" || name == "negative_log")
            return CostModel::NegativeLog;
        throw InputError("unknown cost model '" + name + "' (expected linear or neglog)");
    }

    std::string toString(CostModel model)
    {
        return model == CostModel::NegativeLog ? "neglog" : "linear";
    }
}  // namespace trav::plugin
