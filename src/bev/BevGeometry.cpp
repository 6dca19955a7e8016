#include "trav/bev/BevGeometry.h"

#include "trav/core/Error.h"
#include "trav/drive/DriveSpec.h"

#include <string>

namespace trav::bev
{
    BevGeometry::BevGeometry(int rows, int cols, double resolution)
        : rows_(rows), cols_(cols), resolution_(resolution), half_rows_(rows / 2.0), half_cols_(cols / 2.0)
    {
        if (rows <= 0 || cols <= 0)
            throw InputError("BEV geometry: rows and cols must be > 0, got " + std::to_string(rows) + " x " +
                             std::to_string(cols));
        if (!std::isfinite(resolution) || resolution <= 0.0)
            throw InputError("BEV geometry: resolution must be finite and > 0, got " + std::to_string(resolution));
    }

    BevGeometry BevGeometry::standard()
    {
        return BevGeometry(drive::kBevCells, drive::kBevCells, drive::kBevResolution);
    }
}  // namespace trav::bev
