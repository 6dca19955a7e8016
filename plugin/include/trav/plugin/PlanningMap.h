#pragma once
/// \file
/// \brief A map snapshot prepared for planning under one set of PlanningOptions: state costs, obstacle
/// cells, their distance transform, and the footprint checks built on them.

#include "trav/core/TraversabilityMap.h"
#include "trav/curves/PlanarCostField.h"
#include "trav/curves/PlanarCostGrid.h"
#include "trav/curves/PlanarCurve.h"
#include "trav/plugin/CostLayer.h"
#include "trav/plugin/PlanningOptions.h"

#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace trav::plugin
{
    /// \brief Immutable; shared by the objective, validity checker and motion validator of one solve.
    ///
    /// Cost model: the state cost [1/m] at a point is c(p) of the cell containing it (CostFunction.h);
    /// an unobserved cell, or the world off the map, costs c(unknown_probability) under AllowAtCost and
    /// c(0) under Forbid (such states are invalid anyway). A motion's cost is the exact line integral of
    /// that piecewise-constant field along the chords of its curve, sampled at `integration_step`, and
    /// scaled so that the chords' length equals the curve's length: on a uniform map a motion costs
    /// c * (curve length).
    ///
    /// Obstacle cells ("blocked"): the lethal mask, observed cells with p < lethal_probability, and under
    /// Forbid the unobserved cells. A pose is valid when no cell its footprint touches is blocked and,
    /// under Forbid, the footprint stays on the map.
    class PlanningMap
    {
    public:
        /// \throws trav::InputError for invalid options or a null snapshot.
        PlanningMap(std::shared_ptr<const MapSnapshot> snapshot, const PlanningOptions &options);

        const MapSnapshot &snapshot() const
        {
            return *snapshot_;
        }
        const TraversabilityMap &map() const
        {
            return *snapshot_->map;
        }
        const GridGeometry &geometry() const
        {
            return snapshot_->map->geometry();
        }
        const PlanningOptions &options() const
        {
            return options_;
        }

        /// \name Cost model
        /// @{
        /// \brief State cost [1/m] at a world point [m].
        double stateCostAt(const Eigen::Vector2d &point) const;
        /// \brief Cost of the polyline through `poses` whose true curve has length `curve_length` [m].
        double polylineCost(const std::vector<curves::Pose2D> &poses, double curve_length) const;
        /// \brief The smallest state cost anywhere, on the map or off it: a lower bound for heuristics.
        double minStateCost() const
        {
            return min_state_cost_;
        }
        /// \brief Arc-length step [m] at which motion costs sample curves.
        double integrationStep() const
        {
            return integration_step_;
        }
        /// \brief Arc-length step [m] at which motions are checked.
        double checkStep() const
        {
            return check_step_;
        }
        /// \brief Per-cell state cost [1/m], indexed (x, y).
        const FloatLayer &stateCostLayer() const
        {
            return state_cost_;
        }
        /// \brief The state-cost lower bound per cell for grid heuristics, +inf where no valid state can
        /// have its reference point: the free space eroded by the footprint (the inscribed-radius inflation
        /// of Dolgov et al. 2008 and of nav2's Smac planners, for the reference point rather than the body
        /// centre). Every valid footprint contains the disc of radius rho = referenceDepth() about the
        /// reference point, so a cell is blocked when its centre's distance to the nearest blocked cell
        /// centre is below rho + (1/2 - 1/sqrt(2)) x resolution, and, where the world off the map is blocked
        /// (UnknownPolicy::Forbid), when its centre is closer than rho - resolution / 2 to the map's edge
        /// (the proof is in the implementation). Sound: no valid pose has its reference point in a blocked
        /// cell, so the grid's connectivity never hides a reachable goal. Computed on the first call, then the
        /// same object (thread-safe).
        std::shared_ptr<const curves::PlanarCostGrid> planarCostGrid() const;
        /// \brief The state-cost field of the cost model (curves::PlanarCostFieldSource's contract): the per-cell
        /// state cost [1/m], the off-map cost, the integration step [m]. Computed on the first call, then the
        /// same object (thread-safe).
        std::shared_ptr<const curves::PlanarCostField> planarCostField() const;
        /// @}

        /// \name Validity
        /// @{
        /// \brief True when the footprint at `pose` touches no blocked cell (see above). When invalid and
        /// `why` is given, it receives the first offending cell and the reason.
        bool isPoseValid(const curves::Pose2D &pose, std::string *why = nullptr) const;
        /// \brief Smallest distance [m] between the centre of a cell the footprint at `pose` touches and
        /// the centre of a blocked cell (0 when it touches one; +inf when the map has none). Off-map
        /// cells under Forbid count as blocked at distance 0.
        double clearance(const curves::Pose2D &pose) const;
        /// \brief Blocked mask, indexed (x, y).
        const MaskLayer &blockedLayer() const
        {
            return blocked_;
        }
        /// \brief Distance [m] from each cell centre to the nearest blocked cell centre.
        const FloatLayer &obstacleDistance() const
        {
            return obstacle_distance_;
        }
        /// \brief Why a cell is blocked ("lethal", "unobserved", ...), empty when it is not.
        std::string blockedReason(const CellIndex &cell) const;
        /// @}

    private:
        bool cellBlocked(const CellIndex &cell) const;
        curves::PlanarCostGrid computePlanarCostGrid() const;
        curves::PlanarCostField computePlanarCostField() const;

        std::shared_ptr<const MapSnapshot> snapshot_;
        PlanningOptions options_;
        FloatLayer state_cost_;
        MaskLayer blocked_;
        FloatLayer obstacle_distance_;
        double outside_cost_ = 1.0;
        double min_state_cost_ = 1.0;
        int cover_count_ = 1;        ///< discs covering the footprint (quick accept)
        double cover_radius_ = 0.0;  ///< [m] their radius
        double integration_step_ = 0.05;
        double check_step_ = 0.1;
        bool off_map_blocked_ = true;
        // Derived on first use (planners that need them), then shared: the map itself never changes.
        mutable std::once_flag grid_once_;
        mutable std::shared_ptr<const curves::PlanarCostGrid> grid_;
        mutable std::once_flag field_once_;
        mutable std::shared_ptr<const curves::PlanarCostField> field_;
    };
}  // namespace trav::plugin
