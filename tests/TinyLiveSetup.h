#pragma once
// Test helper for the live cost layer's suites: a short simulated drive and an untrained, seeded tiny network
// for small BEVs, written where a test wants them.
#include "trav/learning/ModelFiles.h"
#include "trav/sim/Simulation.h"

#include <torch/torch.h>

#include <string>

namespace trav::test
{
    /// \brief The off-road summer world (seed 5), `frames` sweeps at the simulator's rate with a 32-beam LiDAR, into
    /// `folder`.
    inline void simulateShortDrive(int frames, const std::string &folder)
    {
        sim::SimulationOptions options;
        options.scenario = sim::Scenario::OffroadSummer;
        options.seed = 5;
        options.frames = frames;
        options.lidar.beams = 32;  // half the default: these tests check the layer, not the LiDAR (CI time)
        sim::simulateDrive(options, folder);
    }

    /// \brief A ResNet-18 of base width 4 with `feature_dim`-dimensional features for a `cells` x `cells` BEV,
    /// weights from seed 1, saved as a model folder.
    inline void saveTinyModel(int cells, int feature_dim, const std::string &folder)
    {
        torch::manual_seed(1);
        learning::NetworkConfig config;
        config.base_width = 4;
        config.feature_dim = feature_dim;
        config.bev_rows = config.bev_cols = cells;
        learning::TraversabilityNet net(config);
        learning::saveModel(net, folder);
    }
}  // namespace trav::test
