#include "trav/plugin/PlanningMap.h"

#include "trav/core/Error.h"
#include "trav/core/GridAlgorithms.h"
#include "trav/curves/SegmentIntegral.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace trav::plugin
{
    namespace
    {
        constexpr double kInfinityGrid = std::numeric_limits<double>::infinity();
    }  // namespace

    PlanningMap::PlanningMap(std::shared_ptr<const MapSnapshot> snapshot, const PlanningOptions &options)
      : snapshot_(std::move(snapshot)), options_(options)
    {
        if (!snapshot_ || !snapshot_->map)
            throw InputError("PlanningMap: no map snapshot given");
        throwIfInvalid(options_, "planning options");

        const TraversabilityMap &m = *snapshot_->map;
        const GridGeometry &g = m.geometry();
        const bool forbid_unknown = options_.unknown_policy == UnknownPolicy::Forbid;
        const double unknown_cost = forbid_unknown ? stateCostOf(0.0, options_.cost)
                                                   : stateCostOf(options_.unknown_probability, options_.cost);
        off_map_blocked_ = forbid_unknown;
        outside_cost_ = unknown_cost;

        state_cost_.resize(g.sizeX(), g.sizeY());
        blocked_.resize(g.sizeX(), g.sizeY());
        min_state_cost_ = outside_cost_;
        const auto &p = m.probabilityLayer();
        const auto &observed = m.observedLayer();
        const auto &lethal = m.lethalLayer();
        for (int y = 0; y < g.sizeY(); ++y)
            for (int x = 0; x < g.sizeX(); ++x)
            {
                const bool seen = observed(x, y) != 0;
                const double cost = seen ? stateCostOf(p(x, y), options_.cost) : unknown_cost;
                state_cost_(x, y) = static_cast<float>(cost);
                min_state_cost_ = std::min(min_state_cost_, static_cast<double>(state_cost_(x, y)));
                const bool obstacle = seen ? (lethal(x, y) != 0 || p(x, y) < options_.lethal_probability)
                                           : forbid_unknown;
                blocked_(x, y) = obstacle ? 1 : 0;
            }
        obstacle_distance_ = euclideanDistanceTransform(blocked_, g.resolution());
        // Discs of the body's width or less covering it, for the quick accept in isPoseValid().
        const VehicleFootprint &fp = options_.footprint;
        cover_count_ = std::max(1, static_cast<int>(std::ceil(fp.length / fp.width - 1e-9)));
        cover_radius_ = std::hypot(fp.length / (2.0 * cover_count_), fp.width / 2.0);
        integration_step_ = options_.integration_step > 0.0 ? options_.integration_step : g.resolution() / 4.0;
        check_step_ = options_.check_step > 0.0 ? options_.check_step : g.resolution() / 2.0;
    }

    double PlanningMap::stateCostAt(const Eigen::Vector2d &point) const
    {
        const CellIndex cell = geometry().cellOf(point);
        return geometry().contains(cell) ? state_cost_(cell.x, cell.y) : outside_cost_;
    }

    double PlanningMap::polylineCost(const std::vector<curves::Pose2D> &poses, double curve_length) const
    {
        const GridGeometry &g = geometry();
        const curves::CellGridPlacement grid{g.resolution(), g.origin().x(), g.origin().y(), g.sizeX(), g.sizeY()};
        const auto stateCostAt = [this](long x, long y) -> double { return state_cost_(x, y); };
        double chord_length = 0.0;
        double integral = 0.0;
        for (std::size_t i = 1; i < poses.size(); ++i)
        {
            const Eigen::Vector2d a(poses[i - 1].x, poses[i - 1].y);
            const Eigen::Vector2d b(poses[i].x, poses[i].y);
            chord_length += (b - a).norm();
            integral += curves::segmentIntegral(grid, stateCostAt, outside_cost_, a.x(), a.y(), b.x(), b.y());
        }
        // The chords are a hair shorter than the curve: scale to the curve's true length.
        return chord_length > 0.0 ? integral * (curve_length / chord_length) : 0.0;
    }

    std::shared_ptr<const curves::PlanarCostGrid> PlanningMap::planarCostGrid() const
    {
        std::call_once(grid_once_, [this] { grid_ = std::make_shared<const curves::PlanarCostGrid>(computePlanarCostGrid()); });
        return grid_;
    }

    std::shared_ptr<const curves::PlanarCostField> PlanningMap::planarCostField() const
    {
        std::call_once(field_once_,
                       [this] { field_ = std::make_shared<const curves::PlanarCostField>(computePlanarCostField()); });
        return field_;
    }

    curves::PlanarCostField PlanningMap::computePlanarCostField() const
    {
        const GridGeometry &g = geometry();
        curves::PlanarCostField field;
        field.resolution = g.resolution();
        field.origin_x = g.origin().x();
        field.origin_y = g.origin().y();
        field.size_x = g.sizeX();
        field.size_y = g.sizeY();
        field.state_cost.resize(g.cellCount());
        for (int y = 0; y < g.sizeY(); ++y)
            for (int x = 0; x < g.sizeX(); ++x)
                field.state_cost[g.linearIndex({x, y})] = state_cost_(x, y);
        field.outside_cost = outside_cost_;
        field.integration_step = integration_step_;
        field.min_state_cost = min_state_cost_;
        return field;
    }

    curves::PlanarCostGrid PlanningMap::computePlanarCostGrid() const
    {
        const GridGeometry &g = geometry();
        curves::PlanarCostGrid grid;
        grid.resolution = g.resolution();
        grid.origin_x = g.origin().x();
        grid.origin_y = g.origin().y();
        grid.size_x = g.sizeX();
        grid.size_y = g.sizeY();
        grid.min_state_cost.resize(g.cellCount());
        // Footprint-aware erosion (the inflation by the inscribed radius of Dolgov et al. 2008 and nav2's
        // Smac planners, made provable for the reference point). Every valid pose keeps its whole
        // rectangle off every blocked cell's square (also one it only touches), and the rectangle contains
        // the closed disc of radius rho = referenceDepth() = min(rear_overhang, length - rear_overhang,
        // width / 2) about the reference point p (the rear axle): so dist(p, square) > rho for every blocked
        // square. For a square of edge r with centre b, |p - b| >= dist(p, square) + r / 2 (in an edge's
        // strip the excess is at least r / 2; in a corner's quadrant |u + v| >= |u| + r / 2 for u, v with
        // non-negative components and |v| = r / sqrt(2)). If p lies in the cell of centre q, |p - q| <=
        // r / sqrt(2), hence EDT(q) = min over blocked b of |q - b| >= rho + r / 2 - r / sqrt(2): a cell
        // whose centre-to-centre distance (the exact EDT) is below that can hold no valid reference point.
        // Likewise, where the world off the map is blocked (Forbid), p stays rho inside the map edge, so a
        // cell whose centre is closer than rho - r / 2 to the edge is blocked. A float margin keeps it sound.
        const double r = g.resolution();
        const double rho = options_.footprint.referenceDepth();
        const double margin = 1e-6 * std::max(1.0, rho);
        const double surely_blocked_within = rho + (0.5 - std::sqrt(0.5)) * r - margin;
        const double edge_within = off_map_blocked_ ? rho - 0.5 * r - margin : -kInfinityGrid;
        for (int y = 0; y < g.sizeY(); ++y)
            for (int x = 0; x < g.sizeX(); ++x)
            {
                const double to_edge = r * (std::min({x, y, g.sizeX() - 1 - x, g.sizeY() - 1 - y}) + 0.5);
                const bool blocked = blocked_(x, y) != 0 || obstacle_distance_(x, y) < surely_blocked_within ||
                                     to_edge < edge_within;
                grid.min_state_cost[g.linearIndex({x, y})] =
                    blocked ? curves::PlanarCostGrid::blocked() : state_cost_(x, y);
            }
        return grid;
    }

    bool PlanningMap::cellBlocked(const CellIndex &cell) const
    {
        if (!geometry().contains(cell))
            return off_map_blocked_;
        return blocked_(cell.x, cell.y) != 0;
    }

    std::string PlanningMap::blockedReason(const CellIndex &cell) const
    {
        std::ostringstream why;
        if (!geometry().contains(cell))
        {
            if (off_map_blocked_)
                why << "off the map (unknown cells are forbidden)";
            return why.str();
        }
        if (blocked_(cell.x, cell.y) == 0)
            return {};
        const TraversabilityMap &m = map();
        if (!m.observed(cell))
            why << "unobserved (unknown cells are forbidden)";
        else if (m.lethal(cell))
            why << "lethal";
        else
            why << "traversability " << m.probability(cell) << " below the lethal threshold "
                << options_.lethal_probability;
        return why.str();
    }

    bool PlanningMap::isPoseValid(const curves::Pose2D &pose, std::string *why) const
    {
        const GridGeometry &g = geometry();
        const VehicleFootprint &fp = options_.footprint;
        const double c = std::cos(pose.yaw);
        const double s = std::sin(pose.yaw);
        const Eigen::Vector2d offset = fp.centerInVehicle();
        const Eigen::Vector2d centre(pose.x + c * offset.x() - s * offset.y(), pose.y + s * offset.x() + c * offset.y());
        const double half_diagonal = std::sqrt(0.5) * g.resolution();
        const double reach = fp.circumscribedRadius();
        const CellIndex centre_cell = g.cellOf(centre);

        // Quick accept: every blocked centre is farther than the body's reach plus two half diagonals,
        // and the body's bounding circle stays on the map (or the world off it is allowed).
        if (g.contains(centre_cell))
        {
            const Eigen::Vector2d lo = g.origin();
            const Eigen::Vector2d hi = g.upperCorner();
            const bool inside = centre.x() - reach >= lo.x() && centre.y() - reach >= lo.y() &&
                                centre.x() + reach < hi.x() && centre.y() + reach < hi.y();
            if ((inside || !off_map_blocked_) &&
                obstacle_distance_(centre_cell.x, centre_cell.y) > reach + 2.0 * half_diagonal)
                return true;
            // Quick reject: a blocked cell's centre lies inside the inscribed circle, so the body covers it.
            if (why == nullptr &&
                obstacle_distance_(centre_cell.x, centre_cell.y) < fp.inscribedRadius() - 2.0 * half_diagonal)
                return false;
        }
        // Quick accept by the discs that cover the body (`cover_count_` along its axis, each of radius
        // `cover_radius_`): each disc's cell is farther from every blocked centre than its radius plus two
        // half diagonals, and (where the world off the map is blocked) each disc stays on the map.
        {
            const Eigen::Vector2d lo = g.origin();
            const Eigen::Vector2d hi = g.upperCorner();
            const double spacing = fp.length / cover_count_;
            bool all_clear = true;
            for (int i = 0; all_clear && i < cover_count_; ++i)
            {
                const double along = -fp.rear_overhang + spacing * (i + 0.5);
                const Eigen::Vector2d disc(pose.x + c * along, pose.y + s * along);
                const CellIndex cell = g.cellOf(disc);
                const bool on_map = disc.x() - cover_radius_ >= lo.x() && disc.y() - cover_radius_ >= lo.y() &&
                                    disc.x() + cover_radius_ < hi.x() && disc.y() + cover_radius_ < hi.y();
                all_clear = g.contains(cell) && (on_map || !off_map_blocked_) &&
                            obstacle_distance_(cell.x, cell.y) > cover_radius_ + 2.0 * half_diagonal;
            }
            if (all_clear)
                return true;
        }
        // Exact: walk the cells the rectangle touches.
        CellIndex offending;
        const bool valid = forEachCellInConvexQuad(fp.corners(pose.x, pose.y, pose.yaw), g, [&](const CellIndex &cell) {
            if (cellBlocked(cell))
            {
                offending = cell;
                return false;
            }
            return true;
        });
        if (!valid && why != nullptr)
        {
            std::ostringstream message;
            const Eigen::Vector2d at = g.cellCenter(offending);
            message << "the footprint touches cell (" << offending.x << ", " << offending.y << ") at ("
                    << at.x() << ", " << at.y() << ") m: " << blockedReason(offending);
            *why = message.str();
        }
        return valid;
    }

    double PlanningMap::clearance(const curves::Pose2D &pose) const
    {
        double smallest = std::numeric_limits<double>::infinity();
        forEachCellInConvexQuad(options_.footprint.corners(pose.x, pose.y, pose.yaw), geometry(),
                                [&](const CellIndex &cell) {
                                    if (!geometry().contains(cell))
                                    {
                                        if (off_map_blocked_)
                                            smallest = 0.0;
                                        return smallest > 0.0;
                                    }
                                    smallest = std::min(smallest, static_cast<double>(obstacle_distance_(cell.x, cell.y)));
                                    return smallest > 0.0;
                                });
        return smallest;
    }
}  // namespace trav::plugin
