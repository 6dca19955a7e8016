#include "trav/plugin/PlanningContext.h"

#include "trav/core/Error.h"

namespace trav::plugin
{
    PlanningContext::PlanningContext(const PlanningOptions &options) : options_(options)
    {
        throwIfInvalid(options_, "planning options");
    }

    PlanningContext::PlanningContext(const PlanningOptions &options, const CostLayer &layer)
      : PlanningContext(options)
    {
        auto latest = layer.latest();
        if (!latest)
            throw InputError("PlanningContext: the cost layer has no map yet");
        pin(std::move(latest));
    }

    void PlanningContext::pin(std::shared_ptr<const MapSnapshot> snapshot)
    {
        map_ = std::make_shared<const PlanningMap>(std::move(snapshot), options_);
    }

    bool PlanningContext::refresh(const CostLayer &layer)
    {
        auto latest = layer.latest();
        if (!latest || (map_ && map_->snapshot().version == latest->version))
            return false;
        pin(std::move(latest));
        return true;
    }

    const PlanningMap &PlanningContext::map() const
    {
        if (!map_)
            throw InputError("PlanningContext: no map pinned");
        return *map_;
    }
}  // namespace trav::plugin
