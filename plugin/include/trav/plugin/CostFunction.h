#pragma once
/// \file
/// \brief The state cost of a cell as a function of its traversability probability.

#include <string>

namespace trav::plugin
{
    /// \brief Shape of the cost function c(p) of the traversability probability p in [0, 1].
    enum class CostModel
    {
        /// c(p) = 1 + w (1 - p): cost grows linearly as traversability drops; c in [1, 1 + w].
        Linear,
        /// c(p) = 1 + w (-ln max(p, p_min)): the negative log-likelihood of traversing, so costs of
        /// independent cells add like log-probabilities; c in [1, 1 - w ln p_min].
        NegativeLog
    };

    /// \brief Parameters of the cost function. The cost is a cost per metre of path [1/m]: a path's
    /// cost is the integral of c(p) along it, so on a perfectly traversable map it equals its length [m].
    struct CostFunctionOptions
    {
        CostModel model = CostModel::Linear;
        /// \brief w >= 0: how much an untraversable cell costs beyond a traversable one.
        double weight = 4.0;
        /// \brief p_min in (0, 1): the NegativeLog model's floor, which bounds the cost.
        double min_probability = 1e-3;

        /// \brief Empty when valid, else what is wrong.
        std::string validate() const;
    };

    /// \brief c(p) >= 1, non-increasing in p, for p in [0, 1] (p is clamped to [0, 1]).
    double stateCostOf(double probability, const CostFunctionOptions &options);

    /// \brief Parses "linear" / "neglog" (also "negative_log"). \throws trav::InputError otherwise.
    CostModel parseCostModel(const std::string &name);
    /// \brief "linear" or "neglog".
    std::string toString(CostModel model);
}  // namespace trav::plugin
