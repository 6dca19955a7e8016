#pragma once
/// \file
/// \brief Private: the loss-curve picture of a training run (one polyline per loss term, moving average).

#include <string>
#include <vector>

namespace trav::learning
{
    /// \brief One curve: a name and a value per step.
    struct LossSeries
    {
        std::string name;
        std::vector<double> values;
    };

    /// \brief Writes a PNG (atomically) of the curves against the step. Non-finite values are skipped. When
    /// `per_epoch` has values (one per epoch, e.g. the validation AUROC in [0, 1]), a second panel below plots
    /// them against the epoch on a [0, 1] axis.
    /// \throws InputError naming the path when it cannot be written.
    void writeLossCurve(const std::string &path, const std::vector<LossSeries> &series, const LossSeries &per_epoch = {});
}  // namespace trav::learning
