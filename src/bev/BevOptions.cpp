#include "trav/bev/BevOptions.h"

#include <cmath>
#include <cstdint>
#include <sstream>

namespace trav::bev
{
    namespace
    {
        constexpr int kMaxCellsPerSide = 20000;
        constexpr int kMaxDilationCells = 8;
        constexpr double kMaxDepthCellDeg = 10.0;
        constexpr std::size_t kMaxVoxels = std::size_t{1} << 30;  // voxel indices are 32-bit

        bool positiveFinite(double value)
        {
            return std::isfinite(value) && value > 0.0;
        }

        bool nonNegativeFinite(double value)
        {
            return std::isfinite(value) && value >= 0.0;
        }

        template <typename T>
        std::string problem(const char *field, const char *requirement, T value)
        {
            std::ostringstream text;
            text << field << ": must be " << requirement << ", got " << value;
            return text.str();
        }

        std::string gridProblem(const BevOptions &o)
        {
            if (o.rows <= 0 || o.rows > kMaxCellsPerSide)
                return problem("rows", "in [1, 20000]", o.rows);
            if (o.cols <= 0 || o.cols > kMaxCellsPerSide)
                return problem("cols", "in [1, 20000]", o.cols);
            if (!positiveFinite(o.resolution))
                return problem("resolution", "finite and > 0", o.resolution);
            return "";
        }

        std::string colouringProblem(const BevOptions &o)
        {
            if (!nonNegativeFinite(o.min_range))
                return problem("min_range", "finite and >= 0", o.min_range);
            if (!positiveFinite(o.depth_cell_deg) || o.depth_cell_deg > kMaxDepthCellDeg)
                return problem("depth_cell_deg", "in (0, 10]", o.depth_cell_deg);
            if (o.depth_dilation_cells < 0 || o.depth_dilation_cells > kMaxDilationCells)
                return problem("depth_dilation_cells", "in [0, 8]", o.depth_dilation_cells);
            if (!nonNegativeFinite(o.depth_tolerance_m))
                return problem("depth_tolerance_m", "finite and >= 0", o.depth_tolerance_m);
            if (!nonNegativeFinite(o.depth_tolerance_ratio))
                return problem("depth_tolerance_ratio", "finite and >= 0", o.depth_tolerance_ratio);
            return "";
        }

        std::string fusionProblem(const BevOptions &o)
        {
            if (!positiveFinite(o.voxel_size))
                return problem("voxel_size", "finite and > 0", o.voxel_size);
            const double half_diagonal = 0.5 * o.resolution * std::hypot(o.rows, o.cols);
            if (!std::isfinite(o.crop_radius) || o.crop_radius < half_diagonal)
                return problem("crop_radius", "finite and at least the BEV's half diagonal", o.crop_radius) +
                       " (half diagonal " + std::to_string(half_diagonal) + " m)";
            if (o.max_age_sweeps < 0)
                return problem("max_age_sweeps", ">= 0 (0: no limit)", o.max_age_sweeps);
            if (!nonNegativeFinite(o.max_age_s))
                return problem("max_age_s", "finite and >= 0 (0: no limit)", o.max_age_s);
            if (o.max_voxels == 0 || o.max_voxels > kMaxVoxels)
                return problem("max_voxels", "in [1, 2^30]", o.max_voxels);
            return "";
        }

        std::string rasterProblem(const BevOptions &o)
        {
            if (!positiveFinite(o.ground_window))
                return problem("ground_window", "finite and > 0", o.ground_window);
            if (!positiveFinite(o.ground_band))
                return problem("ground_band", "finite and > 0", o.ground_band);
            return "";
        }
    }  // namespace

    BevGeometry BevOptions::geometry() const
    {
        return BevGeometry(rows, cols, resolution);
    }

    std::string BevOptions::validate() const
    {
        for (const auto check : {gridProblem, colouringProblem, fusionProblem, rasterProblem})
            if (std::string text = check(*this); !text.empty())
                return text;
        return "";
    }
}  // namespace trav::bev
