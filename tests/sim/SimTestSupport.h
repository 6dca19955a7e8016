#pragma once
/// \file
/// \brief Helpers of the trav::sim tests: a temporary folder, AUROC, error-message checks, small sensors.

#include "TempDir.h"

#include "trav/core/Error.h"
#include "trav/sim/Simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace trav::sim::test
{
    namespace fs = std::filesystem;

    /// \brief A fresh folder under the system's temp folder, removed with its contents at the end.
    using TempDir = trav::test::TempDir;

    /// \brief The area under the ROC curve of `score` separating `negatives` (label 1, should score
    /// higher) from `positives` (label 0): P(score_negative > score_positive) + P(tie) / 2.
    inline double auroc(const std::vector<double> &positives, const std::vector<double> &negatives)
    {
        std::vector<std::pair<double, int>> all;
        for (const double v : positives)
            all.emplace_back(v, 0);
        for (const double v : negatives)
            all.emplace_back(v, 1);
        std::sort(all.begin(), all.end());
        double rank_sum = 0.0;
        for (std::size_t i = 0; i < all.size();)
        {
            std::size_t j = i;
            while (j < all.size() && all[j].first == all[i].first)
                ++j;
            const double rank = (static_cast<double>(i + j) + 1.0) / 2.0;
            for (std::size_t k = i; k < j; ++k)
                rank_sum += all[k].second == 1 ? rank : 0.0;
            i = j;
        }
        const double n1 = static_cast<double>(negatives.size());
        const double n0 = static_cast<double>(positives.size());
        return (rank_sum - n1 * (n1 + 1.0) / 2.0) / (n1 * n0);
    }

    /// \brief The message of the InputError `action` throws (fails the test when it throws none).
    inline std::string inputErrorOf(const std::function<void()> &action)
    {
        try
        {
            action();
        }
        catch (const InputError &error)
        {
            return error.what();
        }
        ADD_FAILURE() << "no InputError thrown";
        return "";
    }

    /// \brief Options of a fast drive for tests: small sensors, few frames.
    inline SimulationOptions smallDrive(Scenario scenario, unsigned seed, int frames)
    {
        SimulationOptions options;
        options.scenario = scenario;
        options.seed = seed;
        options.frames = frames;
        options.lidar.beams = 16;
        options.lidar.columns = 256;
        options.camera.width = 160;
        options.camera.height = 100;
        options.camera.fx = 100.0;
        options.camera.fy = 100.0;
        return options;
    }

    /// \brief The test name of a scenario parameter ("offroad-summer" -> "offroad_summer").
    inline std::string scenarioName(const ::testing::TestParamInfo<Scenario> &info)
    {
        std::string name = toString(info.param);
        std::replace(name.begin(), name.end(), '-', '_');
        return name;
    }
}  // namespace trav::sim::test
