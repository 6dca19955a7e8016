#include "trav/bev/ColouredCloud.h"

#include <algorithm>

namespace trav::bev
{
    std::size_t ColouredCloud::colouredCount() const
    {
        return static_cast<std::size_t>(
            std::count_if(colour.begin(), colour.end(), [](const PointColour &c) { return c.coloured(); }));
    }
}  // namespace trav::bev
