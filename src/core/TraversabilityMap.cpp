#include "trav/core/TraversabilityMap.h"

#include "trav/core/Error.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace trav
{
    TraversabilityMap::TraversabilityMap() : TraversabilityMap(GridGeometry())
    {
    }

    TraversabilityMap::TraversabilityMap(const GridGeometry &geometry)
      : geometry_(geometry)
      , probability_(FloatLayer::Zero(geometry.sizeX(), geometry.sizeY()))
      , observed_(MaskLayer::Zero(geometry.sizeX(), geometry.sizeY()))
      , lethal_(MaskLayer::Zero(geometry.sizeX(), geometry.sizeY()))
    {
    }

    void TraversabilityMap::requireOnGrid(const CellIndex &cell, const char *what) const
    {
        if (!geometry_.contains(cell))
        {
            std::ostringstream message;
            message << what << ": cell (" << cell.x << ", " << cell.y << ") is off the " << geometry_.sizeX()
                    << " x " << geometry_.sizeY() << " grid";
            throw std::out_of_range(message.str());  // the caller's indexing, not the user's input
        }
    }

    float TraversabilityMap::probability(const CellIndex &cell) const
    {
        requireOnGrid(cell, "TraversabilityMap::probability");
        return probability_(cell.x, cell.y);
    }

    bool TraversabilityMap::observed(const CellIndex &cell) const
    {
        requireOnGrid(cell, "TraversabilityMap::observed");
        return observed_(cell.x, cell.y) != 0;
    }

    bool TraversabilityMap::lethal(const CellIndex &cell) const
    {
        requireOnGrid(cell, "TraversabilityMap::lethal");
        return lethal_(cell.x, cell.y) != 0;
    }

    void TraversabilityMap::setObserved(const CellIndex &cell, float probability, bool lethal)
    {
        requireOnGrid(cell, "TraversabilityMap::setObserved");
        if (!(probability >= 0.0F && probability <= 1.0F))
        {
            std::ostringstream message;
            message << "TraversabilityMap::setObserved: probability of cell (" << cell.x << ", " << cell.y
                    << ") must lie in [0, 1], got " << probability;
            throw InputError(message.str());
        }
        probability_(cell.x, cell.y) = probability;
        observed_(cell.x, cell.y) = 1;
        lethal_(cell.x, cell.y) = lethal ? 1 : 0;
    }

    void TraversabilityMap::setUnobserved(const CellIndex &cell)
    {
        requireOnGrid(cell, "TraversabilityMap::setUnobserved");
        probability_(cell.x, cell.y) = 0.0F;
        observed_(cell.x, cell.y) = 0;
        lethal_(cell.x, cell.y) = 0;
    }

    CellState TraversabilityMap::at(const Eigen::Vector2d &point) const
    {
        const CellIndex cell = geometry_.cellOf(point);
        CellState state;
        if (!geometry_.contains(cell))
            return state;
        state.on_grid = true;
        state.observed = observed_(cell.x, cell.y) != 0;
        state.lethal = lethal_(cell.x, cell.y) != 0;
        state.probability = probability_(cell.x, cell.y);
        return state;
    }

    std::optional<float> TraversabilityMap::interpolatedProbability(const Eigen::Vector2d &point) const
    {
        if (!geometry_.contains(point))
            return std::nullopt;
        // Continuous cell coordinates with integer values at cell centres.
        const double u = (point.x() - geometry_.origin().x()) / geometry_.resolution() - 0.5;
        const double v = (point.y() - geometry_.origin().y()) / geometry_.resolution() - 0.5;
        const int x0 = static_cast<int>(std::floor(u));
        const int y0 = static_cast<int>(std::floor(v));
        const double fu = u - x0;
        const double fv = v - y0;
        double weighted = 0.0;
        double weight_sum = 0.0;
        for (int dy = 0; dy <= 1; ++dy)
            for (int dx = 0; dx <= 1; ++dx)
            {
                const CellIndex cell{x0 + dx, y0 + dy};
                if (!geometry_.contains(cell) || observed_(cell.x, cell.y) == 0)
                    continue;
                const double w = (dx != 0 ? fu : 1.0 - fu) * (dy != 0 ? fv : 1.0 - fv);
                weighted += w * probability_(cell.x, cell.y);
                weight_sum += w;
            }
        if (weight_sum <= 1e-12)
            return std::nullopt;
        return static_cast<float>(weighted / weight_sum);
    }

    void TraversabilityMap::setLayers(FloatLayer probability, MaskLayer observed, MaskLayer lethal)
    {
        const auto requireSize = [this](Eigen::Index rows, Eigen::Index cols, const char *layer) {
            if (rows != geometry_.sizeX() || cols != geometry_.sizeY())
            {
                std::ostringstream message;
                message << "TraversabilityMap::setLayers: layer '" << layer << "' is " << rows << " x " << cols
                        << ", the grid is " << geometry_.sizeX() << " x " << geometry_.sizeY();
                throw InputError(message.str());
            }
        };
        requireSize(probability.rows(), probability.cols(), "probability");
        requireSize(observed.rows(), observed.cols(), "observed");
        requireSize(lethal.rows(), lethal.cols(), "lethal");
        for (Eigen::Index y = 0; y < probability.cols(); ++y)
            for (Eigen::Index x = 0; x < probability.rows(); ++x)
            {
                if (observed(x, y) == 0)
                {
                    probability(x, y) = 0.0F;
                    lethal(x, y) = 0;
                    continue;
                }
                observed(x, y) = 1;
                lethal(x, y) = lethal(x, y) != 0 ? 1 : 0;
                const float p = probability(x, y);
                if (!(p >= 0.0F && p <= 1.0F))
                {
                    std::ostringstream message;
                    message << "TraversabilityMap::setLayers: probability of cell (" << x << ", " << y
                            << ") must lie in [0, 1], got " << p;
                    throw InputError(message.str());
                }
            }
        probability_ = std::move(probability);
        observed_ = std::move(observed);
        lethal_ = std::move(lethal);
    }

    std::size_t TraversabilityMap::observedCount() const
    {
        return static_cast<std::size_t>((observed_ != 0).count());
    }
}  // namespace trav
