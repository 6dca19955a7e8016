#pragma once
/// \file
/// \brief Immutable map snapshots and the layer that publishes them atomically.

#include "trav/core/TraversabilityMap.h"

#include <cstdint>
#include <memory>
#include <mutex>

namespace trav::plugin
{
    /// \brief One published map, never modified after publication. Planners hold a snapshot for a whole
    /// solve, so what they see stays consistent while producers publish newer ones.
    struct MapSnapshot
    {
        std::shared_ptr<const TraversabilityMap> map;  ///< never null
        std::uint64_t version = 0;                      ///< 1, 2, ... in publication order
        double stamp = 0.0;                             ///< time of the data [s], producer-defined
    };

    /// \brief The hand-over point between whoever makes maps (a recorded file, the live traversability
    /// pipeline) and whoever plans on them. Thread-safe: any thread may publish while others read.
    class CostLayer
    {
    public:
        CostLayer() = default;
        /// \brief A layer holding one map from the start.
        explicit CostLayer(std::shared_ptr<const TraversabilityMap> map, double stamp = 0.0);

        CostLayer(const CostLayer &) = delete;
        CostLayer &operator=(const CostLayer &) = delete;

        /// \brief Publishes a new map; readers that already hold a snapshot keep theirs.
        /// \throws trav::InputError for a null map. \return the new snapshot's version.
        std::uint64_t publish(std::shared_ptr<const TraversabilityMap> map, double stamp = 0.0);

        /// \brief The latest snapshot, or null before the first publication.
        std::shared_ptr<const MapSnapshot> latest() const;

        /// \brief Version of the latest snapshot (0 before the first publication).
        std::uint64_t version() const;

    private:
        mutable std::mutex mutex_;
        std::shared_ptr<const MapSnapshot> latest_;
    };
}  // namespace trav::plugin
