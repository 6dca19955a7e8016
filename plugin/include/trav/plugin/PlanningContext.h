#pragma once
/// \file
/// \brief The map a planner plans on, pinned for a whole solve and shared by the objective, the validity
/// checker and the motion validator.

#include "trav/plugin/CostLayer.h"
#include "trav/plugin/PlanningMap.h"
#include "trav/plugin/PlanningOptions.h"

#include <memory>

namespace trav::plugin
{
    /// \brief Holds the PlanningMap of one snapshot. Its owner (the planning thread) pins a snapshot
    /// between solves; producers meanwhile publish to the CostLayer without touching what is pinned.
    /// Not thread-safe by itself: pin() and refresh() must not run while a solve uses the context.
    class PlanningContext
    {
    public:
        /// \throws trav::InputError for invalid options.
        explicit PlanningContext(const PlanningOptions &options);
        /// \brief A context with the latest snapshot of `layer` pinned. \throws InputError when empty.
        PlanningContext(const PlanningOptions &options, const CostLayer &layer);

        /// \brief Pins a snapshot (prepares its PlanningMap: O(cells)).
        void pin(std::shared_ptr<const MapSnapshot> snapshot);
        /// \brief Pins the layer's latest snapshot when it is newer than the pinned one.
        /// \return true when the pinned snapshot changed.
        bool refresh(const CostLayer &layer);

        bool hasMap() const
        {
            return map_ != nullptr;
        }
        /// \brief The pinned map. \throws trav::InputError when none is pinned.
        const PlanningMap &map() const;
        /// \brief The pinned map, shared (null when none is pinned).
        std::shared_ptr<const PlanningMap> sharedMap() const
        {
            return map_;
        }
        const PlanningOptions &options() const
        {
            return options_;
        }

    private:
        PlanningOptions options_;
        std::shared_ptr<const PlanningMap> map_;
    };
}  // namespace trav::plugin
