#include "trav/plugin/CostLayer.h"

#include "trav/core/Error.h"

namespace trav::plugin
{
    CostLayer::CostLayer(std::shared_ptr<const TraversabilityMap> map, double stamp)
    {
        publish(std::move(map), stamp);
    }

    std::uint64_t CostLayer::publish(std::shared_ptr<const TraversabilityMap> map, double stamp)
    {
        if (!map)
            throw InputError("CostLayer::publish: no map given");
        auto snapshot = std::make_shared<MapSnapshot>();
        snapshot->map = std::move(map);
        snapshot->stamp = stamp;
        std::lock_guard<std::mutex> lock(mutex_);
        snapshot->version = latest_ ? latest_->version + 1 : 1;
        latest_ = std::move(snapshot);
        return latest_->version;
    }

    std::shared_ptr<const MapSnapshot> CostLayer::latest() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return latest_;
    }

    std::uint64_t CostLayer::version() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return latest_ ? latest_->version : 0;
    }
}  // namespace trav::plugin
