#pragma once
// Small hand-made maps and helpers shared by the plugin tests.

#include "trav/core/TraversabilityMap.h"
#include "trav/plugin/TraversabilitySetup.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <memory>
#include <random>

namespace trav::test
{
    /// An all-observed map of constant probability p.
    inline std::shared_ptr<TraversabilityMap> uniformMap(double resolution, int cells, float p)
    {
        auto map = std::make_shared<TraversabilityMap>(GridGeometry(resolution, {0.0, 0.0}, cells, cells));
        FloatLayer probability = FloatLayer::Constant(cells, cells, p);
        map->setLayers(probability, MaskLayer::Ones(cells, cells), MaskLayer::Zero(cells, cells));
        return map;
    }

    /// An all-observed map of random probabilities in [0.2, 1].
    inline std::shared_ptr<TraversabilityMap> randomMap(double resolution, int cells, unsigned seed)
    {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> p(0.2F, 1.0F);
        auto map = std::make_shared<TraversabilityMap>(GridGeometry(resolution, {0.0, 0.0}, cells, cells));
        FloatLayer probability(cells, cells);
        for (int y = 0; y < cells; ++y)
            for (int x = 0; x < cells; ++x)
                probability(x, y) = p(rng);
        map->setLayers(probability, MaskLayer::Ones(cells, cells), MaskLayer::Zero(cells, cells));
        return map;
    }

    inline ompl::base::ScopedState<ompl::base::SE2StateSpace> se2State(const ompl::base::StateSpacePtr &space,
                                                                       double x, double y, double yaw)
    {
        ompl::base::ScopedState<ompl::base::SE2StateSpace> s(space);
        s->setXY(x, y);
        s->setYaw(yaw);
        return s;
    }
}  // namespace trav::test
