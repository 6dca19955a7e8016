#pragma once
/// \file
/// \brief Hybrid-A* for OMPL SE(2)-type spaces, after Dolgov, Thrun, Montemerlo and Diebel, "Practical
/// search techniques in path planning for autonomous driving" (2008), with the features of nav2's Smac
/// Hybrid-A* (analytic expansion, turning / reversing / direction-change penalties, lazy obstacle
/// heuristic), costs taken from any ompl::base::OptimizationObjective. Knows only OMPL and trav::curves.

#include <ompl/base/Planner.h>

#include <cstddef>
#include <memory>

namespace trav::planners
{
    /// \brief Hybrid-A* (Dolgov et al. 2008, "Practical search techniques in path planning for autonomous
    /// driving") as an OMPL planner for ompl::base::SE2StateSpace (forward only), DubinsStateSpace (forward
    /// only) and ReedsSheppStateSpace (forward and reverse).
    ///
    /// **Search space.** The space's bounds [m] define the area. Nodes carry continuous poses (x, y [m],
    /// yaw [rad]); the closed set holds at most one node per lattice cell (x cell, y cell, heading bin) with
    /// cells of `cell_size` [m] and `heading_bins` bins of 2 pi / heading_bins [rad]. Headings are kept
    /// exactly on the lattice start yaw + k * bin [rad], so primitives are tabulated per bin.
    ///
    /// **Primitives.** From each node: a straight step of `step_length` [m] (default sqrt(2) cell_size
    /// + 0.01 %, so that every child leaves its parent's cell) and, per side, `curvature_count` arcs of
    /// curvatures (j / curvature_count) / R, j = 1..count, R the minimum turning radius [m], each turning
    /// by the fewest whole heading bins whose chord is at least the step; mirrored in reverse for
    /// Reeds-Shepp. For SE2 the child is the arc's end and the motion the SE2 (straight) interpolation to it
    /// (a chord); for Dubins / Reeds-Shepp the motion is the space's own curve (the short arc).
    ///
    /// **Costs and validity.** Only from the problem's objective (PathLengthOptimizationObjective when it
    /// has none): primitive cost = objective->motionCost(parent, child) x `non_straight_penalty` (arcs)
    /// x `reverse_penalty` (reverse) (+) `direction_change_penalty` (combineCosts, per change of driving
    /// direction); costs add with combineCosts and compare with isCostBetterThan. Scaling a cost by a
    /// penalty or the heuristic weight multiplies its value(), which assumes an additive objective (as all
    /// path-integral objectives are). Validity only from si->isValid and si->checkMotion, so the space
    /// information's motion validator is used.
    ///
    /// **Heuristic.** heuristic_weight x max(objective->motionCostHeuristic(state, goal) [an obstacle-free
    /// bound from the objective], cost-aware 2D grid bound). The grid bound (`use_obstacle_heuristic`) is a
    /// backward A* from the goal over the objective's trav::curves::PlanarCostGrid when the objective is a
    /// PlanarCostGridSource, else over stateCost() sampled at cell centres (blocking nothing; this assumes
    /// motionCost integrates stateCost per metre), merged into blocks of `obstacle_heuristic_downsample`^2
    /// cells costing their cheapest cell. Edge (a, b) costs cos(pi/8) x centre distance [m] x min(c_a, c_b),
    /// edges into blocked cells do not exist: an 8-connected path between two cell centres is never longer
    /// than the straight segment (cos(pi/8) = 1 / the worst octile-to-Euclidean ratio), and charging the
    /// cheaper cell of each edge never charges a cell the continuous path only clips. The value at a state
    /// is reduced by (r / sqrt(2)) (c_cell + c_goal_cell) [r the block size, m] for the positions inside the
    /// end cells, so it stays below any continuous path's cost (up to the grid's own discretisation). It runs
    /// lazily (nav2's trick): each solve starts it at the goal aimed at the start, and a query of an
    /// unsettled cell resumes it re-aimed at that cell; a 40 m query on a 300 x 300 grid settles a few
    /// thousand cells. The grid's blocked cells are the objective's: trav's TraversabilityObjective
    /// erodes the free space by the disc every valid footprint contains about the reference point
    /// (PlanningMap::planarCostGrid(); the inscribed-radius inflation of Dolgov et al. 2008 and nav2's Smac
    /// Hybrid-A*), so the bound sees passages too narrow for the body. A state whose cell the grid cannot
    /// connect to the goal (blocked cells) has no valid
    /// path: it is still searched, after all others, for approximate solutions. With heuristic_weight 1
    /// both terms are admissible.
    ///
    /// **Goal, analytic expansion, termination.** Any ompl::base::Goal: every expanded state is checked with
    /// goal->isSatisfied. A GoalSampleableRegion gives one goal state (sampled once, kept until clear()),
    /// used by the heuristic and by the analytic expansion: the curve from the expanded node to the goal
    /// (SE2: the Dubins curve of the turning radius; Dubins: the space's; Reeds-Shepp: the space's and, when
    /// reversing is penalised, the forward Dubins curve too), densified every step_length [m], each piece
    /// checked with si->checkMotion and costed with the penalties. It is tried from the start, then every
    /// max(1, floor(d / (analytic_expansion_ratio x cell_size))) expansions, d [m] the expanded node's
    /// distance to the goal (so at every expansion once d < ratio x cell_size), and only where it can beat
    /// the best connection so far. A connection (or an expanded state satisfying the goal) of cost C is
    /// queued as a goal entry with key C / `acceptance_factor` and the search ends when it is popped, i.e.
    /// once C <= acceptance_factor x (g + heuristic_weight x h) of every open node: the result costs at most
    /// heuristic_weight x acceptance_factor times the optimum of the penalised costs over the lattice and its
    /// analytic completions. With neutral penalties (1, 1, 0), heuristic_weight 1 and acceptance_factor 1 the
    /// search minimises the objective (up to the lattice). When the termination condition stops the search
    /// first, the best connection is still returned (EXACT_SOLUTION); without one, the expanded node closest
    /// to the goal (GoalRegion::distanceGoal, else the heuristic) as APPROXIMATE_SOLUTION.
    ///
    /// **Defaults.** heuristic_weight 1.5 and acceptance_factor 1.2 bound the cost by 1.8 x the optimum of
    /// the penalised costs. Measured on a 60 m x 60 m map of 0.2 m cells (300 x 300) with smooth costs
    /// 1..3 /m and 40 square obstacles, 30 random 40 m queries, R = 5 m, 72 headings, against the best paths
    /// of 2 s runs with weight 1 and acceptance 1, the paths cost on average 1.6 % (SE2), 0.8 % (Dubins)
    /// and 2.8 % (Reeds-Shepp) more (at worst 8 %, 4 %, 17 %), for a median solve time of 1.5 / 2.4 /
    /// 4.9 ms on the 2-core development machine. non_straight_penalty 1.05 raises a path's cost by at most
    /// 5 % (only turns pay it); reverse_penalty (1.2) only applies where reversing is possible. Use
    /// 1 / 1 / 1 / 1 / 0 (weight, acceptance, non-straight, reverse, direction change) for optimal paths.
    ///
    /// **Conventions.** solve() checks the termination condition every 8 expansions (and inside long 2D
    /// heuristic runs); clear() then solve() repeats the result; no static mutable state, so planners on
    /// different threads are independent (the space information, validity checker and objective must be
    /// safe for concurrent const use). All memory (node pool with its OMPL states, closed set, heaps) is
    /// kept between solves; nothing is allocated per expansion once warm.
    ///
    /// **Parameters** (all through params(), so OMPL's Benchmark and config files can set them; setters
    /// reject invalid values with OMPL_ERROR and keep the old value; changing a structural one re-runs
    /// setup() at the next solve()):
    /// | name | default | meaning |
    /// |---|---|---|
    /// | cell_size | 0 | closed-set cell [m]; 0 = the objective's PlanarCostGrid resolution, else the larger bounds extent / 300 |
    /// | heading_bins | 72 | heading bins per turn (4..1440) |
    /// | turning_radius | 5.0 | minimum turning radius [m] for SE2 (> 0); Dubins / Reeds-Shepp use the space's (a differing value is warned about and ignored) |
    /// | curvature_count | 1 | arcs per side and direction (1..16) |
    /// | step_length | 0 | primitive step [m]; 0 = sqrt(2) cell_size (1 + 1e-4); shorter values are raised to that |
    /// | non_straight_penalty | 1.05 | factor (>= 1) on arc costs |
    /// | reverse_penalty | 1.2 | factor (>= 1) on reverse costs (Reeds-Shepp); 2 (nav2 Smac's) floods the search: docs/BENCHMARKS.md |
    /// | direction_change_penalty | 0.0 | cost (>= 0) added per change between forward and reverse |
    /// | heuristic_weight | 1.5 | weight (>= 1) of the heuristic in the search order |
    /// | acceptance_factor | 1.2 | (>= 1) how far above the smallest open key a goal connection may be and end the search |
    /// | use_obstacle_heuristic | true | use the cost-aware 2D grid heuristic |
    /// | obstacle_heuristic_downsample | 1 | grid cells merged per 2D-heuristic cell along x and y (1..8); merging hides one-cell walls and gaps (a small robot's doorways): 2 made indoor queries up to 13x slower, docs/BENCHMARKS.md |
    /// | analytic_expansion_ratio | 3.5 | (> 0) larger = analytic expansion tried more often |
    /// | use_primitive_tables | true | use the precomputed primitive fast paths below when the objective / motion validator offer them |
    /// | use_curve_length_table | true | take the heuristic's Dubins / Reeds-Shepp length from a table of lattice poses around the goal (below) |
    ///
    /// **Precomputed primitives** (`use_primitive_tables`; Dolgov et al. 2008 and nav2's Smac Hybrid-A*
    /// precompute their primitives likewise). Per root and heading bin, the world-frame offsets of the poses
    /// at which the objective samples each primitive and at which the motion validator checks it are
    /// tabulated (trav/curves/PlanarCostField.h), for the primitives whose real motion is known in closed
    /// form (every primitive in SE2: the chord; else straight steps and arcs of the space's radius of at
    /// most a quarter turn: the Dubins / Reeds-Shepp curve between their ends is the arc). When the
    /// objective is a curves::PlanarCostFieldSource, such a primitive costs the exact line integral of the
    /// field along the tabulated chords, scaled to the arc length, which is what motionCost() computes (up
    /// to round-off in the sample positions); when the space information's motion validator is a
    /// curves::PlanarMotionSampling, it is checked by si->isValid at the validator's own tabulated poses
    /// instead of checkMotion(). With a field, the curve term of the heuristic is min_state_cost x the curve
    /// length (the objective's motionCostHeuristic by the field's contract), and the curve is not solved
    /// where the 2D bound exceeds min_state_cost x the shorter LSL / RSR path (an upper bound of the curve
    /// length), since the max then is the 2D bound: heuristic values are unchanged. The pieces of an
    /// analytic connection by the space's own curve are costed on the field too (the connection's own
    /// samples at the integration step), and their motions are checked only when the connection would
    /// improve the best one (the outcome of checking first). An ob::GoalState (exactly that class) is asked
    /// for its curve distance only where the Euclidean distance, a lower bound of it, is within the threshold
    /// or below the best approximate distance so far. Other objectives and validators take the general
    /// path; `use_primitive_tables` false restores it everywhere (the searches agree: tests compare them).
    ///
    /// **Curve-length table** (`use_curve_length_table`, on the field path only; nav2's Smac Hybrid-A*
    /// precomputes the same distance table). The heuristic's curve length from a state to the goal is read
    /// from a table indexed by the state's pose in the goal's frame rounded to the lattice (cell_size along
    /// both goal axes, heading bins), each entry the exact curve length from that lattice pose, solved the
    /// first time it is asked for and kept between solves (the lengths depend only on the relative pose, so
    /// they serve every goal). The rounding is the closed set's own (a pose at most cell_size / sqrt(2) [m]
    /// and half a bin away), so the value can differ from the state's exact length by about that much. The
    /// entries (16 bytes each, at most 2^21) live in a hash table kept by the planner: a fresh planner pays
    /// one solve per lattice pose its search asks for, a planner that replans pays almost none.
    class HybridAStar : public ompl::base::Planner
    {
    public:
        /// \brief A planner for `si`, whose state space must be an SE2StateSpace (or DubinsStateSpace /
        /// ReedsSheppStateSpace, also derived ones).
        /// \throws ompl::Exception when it is not.
        explicit HybridAStar(const ompl::base::SpaceInformationPtr &si);
        ~HybridAStar() override;

        HybridAStar(const HybridAStar &) = delete;
        HybridAStar &operator=(const HybridAStar &) = delete;

        using ompl::base::Planner::solve;
        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        /// \brief Derives cell size [m], turning radius [m], step [m], primitives, closed set and the 2D cost
        /// grid from the space, its bounds, the objective and the parameters.
        void setup() override;
        /// \brief Forgets the search, the start and goal states taken from the problem and the 2D grid (read
        /// again at the next solve()).
        void clear() override;
        /// \brief All nodes of the last search (roots as start vertices) with parent -> child edges weighted by
        /// the penalised primitive cost, and the last solution's analytic tail ending in a goal vertex.
        void getPlannerData(ompl::base::PlannerData &data) const override;

        /// \brief Closed-set cell [m]; 0 = automatic.
        void setCellSize(double cell_size);
        double getCellSize() const
        {
            return cell_size_;
        }
        /// \brief Heading bins per full turn (4..1440).
        void setHeadingBins(unsigned int bins);
        unsigned int getHeadingBins() const
        {
            return heading_bins_;
        }
        /// \brief Minimum turning radius [m] (> 0) used with an SE2StateSpace.
        void setTurningRadius(double radius);
        double getTurningRadius() const
        {
            return turning_radius_;
        }
        /// \brief Arcs per side and driving direction (1..16), curvatures j / (count R) [1/m].
        void setCurvatureCount(unsigned int count);
        unsigned int getCurvatureCount() const
        {
            return curvature_count_;
        }
        /// \brief Primitive step [m] (>= 0); 0 = automatic.
        void setStepLength(double step);
        double getStepLength() const
        {
            return step_length_;
        }
        /// \brief Factor (>= 1) on the cost of arcs.
        void setNonStraightPenalty(double penalty);
        double getNonStraightPenalty() const
        {
            return non_straight_penalty_;
        }
        /// \brief Factor (>= 1) on the cost of reverse motions.
        void setReversePenalty(double penalty);
        double getReversePenalty() const
        {
            return reverse_penalty_;
        }
        /// \brief Cost (>= 0) added per change of driving direction.
        void setDirectionChangePenalty(double penalty);
        double getDirectionChangePenalty() const
        {
            return direction_change_penalty_;
        }
        /// \brief Heuristic weight (>= 1); 1 keeps the heuristic admissible.
        void setHeuristicWeight(double weight);
        double getHeuristicWeight() const
        {
            return heuristic_weight_;
        }
        /// \brief Factor (>= 1) by which a goal connection may exceed the smallest open key and still end the
        /// search; 1 = weighted A* termination.
        void setAcceptanceFactor(double factor);
        double getAcceptanceFactor() const
        {
            return acceptance_factor_;
        }
        /// \brief Whether the cost-aware 2D grid heuristic is used.
        void setUseObstacleHeuristic(bool use);
        bool getUseObstacleHeuristic() const
        {
            return use_obstacle_heuristic_;
        }
        /// \brief Cells of the planar cost grid merged per 2D-heuristic cell along x and y (1..8); see the
        /// class documentation.
        void setObstacleHeuristicDownsample(unsigned int factor);
        unsigned int getObstacleHeuristicDownsample() const
        {
            return obstacle_heuristic_downsample_;
        }
        /// \brief How often analytic expansion is tried (> 0); see the class documentation.
        void setAnalyticExpansionRatio(double ratio);
        double getAnalyticExpansionRatio() const
        {
            return analytic_expansion_ratio_;
        }

        /// \brief Whether the precomputed primitive fast paths are used where offered (see the class docs).
        void setUsePrimitiveTables(bool use);
        bool getUsePrimitiveTables() const
        {
            return use_primitive_tables_;
        }

        /// \brief Whether the heuristic's curve lengths come from the lazily filled table (see the class docs).
        void setUseCurveLengthTable(bool use);
        bool getUseCurveLengthTable() const
        {
            return use_curve_length_table_;
        }

        /// \brief Nodes expanded by the last solve().
        std::size_t expandedNodeCount() const;
        /// \brief Cells the 2D heuristic settled during the last solve().
        std::size_t heuristicCellCount() const;
        /// \brief Curve lengths the heuristic's table has solved since setup() built it (0 without it).
        std::size_t curveLengthTableSolvedCount() const;
        /// \brief Values in use after setup(): cell [m], turning radius [m], step [m]; 0 before.
        double effectiveCellSize() const;
        double effectiveTurningRadius() const;
        double effectiveStepLength() const;

    private:
        struct Impl;

        void invalidateSetup();

        double cell_size_ = 0.0;
        unsigned int heading_bins_ = 72;
        double turning_radius_ = 5.0;
        unsigned int curvature_count_ = 1;
        double step_length_ = 0.0;
        double non_straight_penalty_ = 1.05;
        double reverse_penalty_ = 1.2;
        double direction_change_penalty_ = 0.0;
        double heuristic_weight_ = 1.5;
        double acceptance_factor_ = 1.2;
        bool use_obstacle_heuristic_ = true;
        unsigned int obstacle_heuristic_downsample_ = 1;
        double analytic_expansion_ratio_ = 3.5;
        bool use_primitive_tables_ = true;
        bool use_curve_length_table_ = true;

        std::unique_ptr<Impl> impl_;
    };
}  // namespace trav::planners
