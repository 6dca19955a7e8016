#include "trav/planners/HybridAStar.h"

#include "trav/curves/OmplCompat.h"
#include "trav/curves/RobustDubinsStateSpace.h"

#include "CurveLengthTable.h"
#include "LatticeIndex.h"
#include "MotionPrimitives.h"
#include "ObstacleHeuristic.h"
#include "PrimitiveTables.h"

#include "trav/curves/PlanarCostField.h"
#include "trav/curves/PlanarCostGrid.h"
#include "trav/curves/PlanarCurve.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

namespace trav::planners
{
    namespace ob = ompl::base;
    namespace og = ompl::geometric;

    namespace
    {
        constexpr double kInf = std::numeric_limits<double>::infinity();
        using SE2State = ob::SE2StateSpace::StateType;

        /// A search node: a continuous pose on the heading lattice of its root.
        struct Node
        {
            double x = 0.0;      // [m]
            double y = 0.0;      // [m]
            double g = 0.0;      // penalised cost from the root (Cost value)
            double h = 0.0;      // unweighted heuristic (Cost value)
            double key = 0.0;    // g (+) weight h, the heap key it was last pushed with
            double edge = 0.0;   // penalised cost of the primitive from the parent
            ob::State *state = nullptr;
            int parent = -1;
            int k = 0;           // heading lattice index: yaw = root yaw + k * bin
            int root = 0;
            bool reverse = false;  // reached by a reverse primitive
            bool moved = false;    // reached by a primitive (false for roots)
            bool closed = false;
            bool far = false;      // the 2D grid does not connect its cell to the goal
        };

        /// A heap entry; node < 0 marks a goal connection (its key is the connection's cost).
        struct HeapEntry
        {
            double key;
            double h;
            int node;
            bool far;
        };

        bool isSE2Type(const ob::StateSpacePtr &space)
        {
            return dynamic_cast<const ob::SE2StateSpace *>(space.get()) != nullptr;
        }
    }  // namespace

    struct HybridAStar::Impl
    {
        explicit Impl(const ob::SpaceInformationPtr &space_information)
          : si_ptr(space_information), si(space_information.get()), curve(space_information->getStateSpace())
        {
            cost_probe = si->allocState();
        }

        ~Impl()
        {
            for (ob::State *s : all_states)
                si->freeState(s);
            for (ob::State *s : tail_states)
                si->freeState(s);
            si->freeState(cost_probe);
            freeProblemStates();
        }

        Impl(const Impl &) = delete;
        Impl &operator=(const Impl &) = delete;

        // ---- fixed ----
        ob::SpaceInformationPtr si_ptr;
        ob::SpaceInformation *si;
        curves::PlanarCurveModel curve;

        // ---- setup() ----
        bool configured = false;
        ob::OptimizationObjectivePtr opt;
        double cell = 0.0;
        double radius = 0.0;
        double step = 0.0;
        double xmin = 0.0, ymin = 0.0, xmax = 0.0, ymax = 0.0;
        std::int64_t nx = 0, ny = 0;
        int bins = 0;
        double bin_size = 0.0;
        detail::MotionPrimitiveSet prims;
        detail::LatticeIndex index;
        detail::ObstacleHeuristic obstacle;
        detail::CurveLengthTable curve_table;  // kept between solves: its entries hold for every goal
        // The grid `obstacle` was built from and its downsampling: an unchanged grid (the same object from
        // the objective, PlanarCostGrid.h) is not rebuilt after clear().
        std::shared_ptr<const curves::PlanarCostGrid> obstacle_grid;
        unsigned obstacle_downsample = 0;
        bool grid_from_source = false;
        bool grid_stale = false;
        // Analytic connections to try: SE2 -> Dubins of the turning radius; Dubins -> the space's;
        // Reeds-Shepp -> the space's, and the forward-only Dubins curve when reversing is penalised.
        std::shared_ptr<ob::DubinsStateSpace> dubins_space;
        std::vector<std::unique_ptr<curves::PlanarCurveModel>> analytic_curves;
        // Fast paths (PlanarCostField.h): primitive costs from the objective's field, primitive checks at
        // the motion validator's own sample poses.
        // never null; empty: motionCost() / motionCostHeuristic()
        std::shared_ptr<const curves::PlanarCostField> field = std::make_shared<const curves::PlanarCostField>();
        bool field_from_source = false;
        bool field_stale = false;
        bool fast_check = false;
        double check_step = 0.0;
        double check_yaw_step = 0.0;

        // ---- problem states (kept until clear() or a new problem definition) ----
        std::weak_ptr<ob::ProblemDefinition> pdef_seen;  // whose start / goal states these are
        std::vector<ob::State *> starts;
        ob::State *goal_state = nullptr;

        // ---- search (memory kept between solves) ----
        std::vector<ob::State *> all_states;
        std::vector<ob::State *> free_states;
        std::vector<Node> nodes;
        std::vector<HeapEntry> heap;
        std::vector<std::vector<detail::PrimitiveDelta>> tables;  // per root
        std::vector<detail::PrimitiveTables> prim_tables;          // per root
        std::size_t curve_heuristic_skipped = 0;
        std::vector<double> root_yaw;
        std::vector<int> root_bin;
        bool obstacle_active = false;
        double weight = 1.0;
        double acceptance = 1.0;

        bool have_best = false;
        int best_node = -1;
        double best_cost = 0.0;
        std::vector<curves::Pose2D> best_tail;
        std::vector<curves::Pose2D> tail_scratch;
        std::vector<ob::State *> tail_states;
        std::vector<ob::State *> tail_view;
        ob::State *cost_probe = nullptr;  // interior samples of analytic pieces (allocated in the constructor)

        std::size_t expanded = 0;
        std::size_t heuristic_cells = 0;
        curves::Pose2D goal_pose;
        detail::TrigPose goal_trig;
        std::shared_ptr<og::PathGeometric> last_path;
        int last_path_node = -1;
        std::size_t last_tail = 0;

        void freeProblemStates()
        {
            for (ob::State *s : starts)
                si->freeState(s);
            starts.clear();
            if (goal_state != nullptr)
                si->freeState(goal_state);
            goal_state = nullptr;
        }

        ob::State *take()
        {
            if (free_states.empty())
            {
                ob::State *s = si->allocState();
                all_states.push_back(s);
                return s;
            }
            ob::State *s = free_states.back();
            free_states.pop_back();
            return s;
        }

        void resetSearch()
        {
            free_states = all_states;
            nodes.clear();
            heap.clear();
            index.clear();
            tables.clear();
            prim_tables.clear();
            curve_heuristic_skipped = 0;
            root_yaw.clear();
            root_bin.clear();
            have_best = false;
            best_node = -1;
            best_tail.clear();
            expanded = 0;
            heuristic_cells = 0;
            last_path.reset();
            last_path_node = -1;
            last_tail = 0;
        }

        bool better(double a, double b) const
        {
            return opt->isCostBetterThan(ob::Cost(a), ob::Cost(b));
        }

        /// True when entry a is popped after entry b.
        bool after(const HeapEntry &a, const HeapEntry &b) const
        {
            if (a.far != b.far)
                return a.far;
            if (a.key != b.key)
            {
                if (better(b.key, a.key))
                    return true;
                if (better(a.key, b.key))
                    return false;
            }
            return a.h > b.h;
        }

        void push(const HeapEntry &entry)
        {
            heap.push_back(entry);
            std::push_heap(heap.begin(), heap.end(),
                           [this](const HeapEntry &a, const HeapEntry &b) { return after(a, b); });
        }

        HeapEntry pop()
        {
            std::pop_heap(heap.begin(), heap.end(),
                          [this](const HeapEntry &a, const HeapEntry &b) { return after(a, b); });
            const HeapEntry e = heap.back();
            heap.pop_back();
            return e;
        }

        double keyOf(double g, double h) const
        {
            return opt->combineCosts(ob::Cost(g), ob::Cost(weight == 1.0 ? h : weight * h)).value();
        }

        /// The unweighted heuristic of a state; `far` when the 2D grid cannot reach the goal from it.
        double heuristic(const ob::State *state, double x, double y, bool &far,
                         const ob::PlannerTerminationCondition &ptc)
        {
            far = false;
            if (field->empty() || goal_state == nullptr)
            {
                double h = goal_state != nullptr ? opt->motionCostHeuristic(state, goal_state).value()
                                                 : opt->identityCost().value();
                if (obstacle_active)
                {
                    const double h2 = obstacle.lowerBound(x, y, &ptc);
                    if (h2 == kInf)
                        far = true;
                    else if (better(h, h2))
                        h = h2;
                }
                return h;
            }
            // The objective's motionCostHeuristic is min_state_cost x the curve length (PlanarCostField.h);
            // skip solving the curve where the 2D bound exceeds it for sure (it exceeds an upper bound of
            // the curve length), since the heuristic is the max of both: the value does not change.
            double h2 = -kInf;
            const curves::Pose2D from = curves::PlanarCurveModel::pose(state);
            if (obstacle_active)
            {
                h2 = obstacle.lowerBound(x, y, &ptc);
                if (h2 == kInf)
                {
                    far = true;
                    h2 = -kInf;
                }
                else if (curve.kind() != curves::CurveKind::Straight)
                {
                    const detail::TrigPose a{from.x, from.y, from.yaw, std::cos(from.yaw), std::sin(from.yaw)};
                    const double upper =
                        field->min_state_cost *
                        detail::curveLengthUpperBound(a, goal_trig, radius, curve.kind() == curves::CurveKind::ReedsShepp);
                    if (h2 > upper * (1.0 + 1e-9) + 1e-12)
                    {
                        ++curve_heuristic_skipped;
                        return h2;
                    }
                }
            }
            const double length =
                curve_table.enabled() ? curve_table.length(from, goal_trig) : curve.length(state, goal_state);
            const double h = field->min_state_cost * length;
            return better(h, h2) ? h2 : h;
        }

        std::int64_t cellOf(double x, double y, int heading_bin) const
        {
            const auto ix = static_cast<std::int64_t>((x - xmin) / cell);
            const auto iy = static_cast<std::int64_t>((y - ymin) / cell);
            return ((std::min(iy, ny - 1) * nx + std::min(ix, nx - 1)) * bins) + heading_bin;
        }

        bool inBounds(double x, double y) const
        {
            return x >= xmin && x <= xmax && y >= ymin && y <= ymax;
        }

        int headingBin(int root, int k) const
        {
            return (k + root_bin[static_cast<std::size_t>(root)]) % bins;
        }

        void offer(int node, double cost, std::vector<curves::Pose2D> *tail)
        {
            if (have_best && !better(cost, best_cost))
                return;
            have_best = true;
            best_node = node;
            best_cost = cost;
            if (tail != nullptr)
                best_tail.swap(*tail);
            else
                best_tail.clear();
            // Popped once it is <= acceptance x every open key: cost <= acceptance x weight x optimum.
            push({acceptance == 1.0 ? cost : cost / acceptance, -1.0, -1, false});
        }

        /// Penalised cost of one piece of a connection whose motion cost is `c`, with its driving direction.
        double pieceCost(const ob::State *a, const ob::State *b, bool &reverse, double non_straight, double reverse_pen,
                         double c) const
        {
            const curves::Pose2D pa = curves::PlanarCurveModel::pose(a);
            const curves::Pose2D pb = curves::PlanarCurveModel::pose(b);
            const double along = (pb.x - pa.x) * std::cos(pa.yaw) + (pb.y - pa.y) * std::sin(pa.yaw);
            reverse = along < 0.0;
            if (std::abs(curves::wrapAngle(pb.yaw - pa.yaw)) > 1e-9)
                c *= non_straight;
            if (reverse)
                c *= reverse_pen;
            return c;
        }

        /// Tries to connect node `idx` to the goal state by each analytic curve.
        void tryAnalytic(int idx, double non_straight, double reverse_pen, double change_pen)
        {
            for (const auto &curve_model : analytic_curves)
                tryAnalytic(idx, *curve_model, non_straight, reverse_pen, change_pen);
        }

        void tryAnalytic(int idx, const curves::PlanarCurveModel &analytic, double non_straight, double reverse_pen,
                         double change_pen)
        {
            const Node n = nodes[static_cast<std::size_t>(idx)];
            // The curve is evaluated lazily, every 8th sample first, so that a blocked connection (the
            // usual case) costs one path computation and a few interpolations.
            const double rho = analytic.turningRadius();
            const auto *dubins = analytic.kind() == curves::CurveKind::Dubins
                                     ? static_cast<const ob::DubinsStateSpace *>(analytic.space().get())
                                     : nullptr;
            const auto *rs = analytic.kind() == curves::CurveKind::ReedsShepp
                                 ? static_cast<const ob::ReedsSheppStateSpace *>(analytic.space().get())
                                 : nullptr;
            if (dubins == nullptr && rs == nullptr)
                return;
            curves::ompl_compat::DubinsPath dubins_path;
            curves::ompl_compat::ReedsSheppPath rs_path;
            double length = 0.0;
            if (dubins != nullptr)
            {
                // OMPL's dubins() can abort on an assert (RobustDubinsStateSpace.h): avoid it when we can.
                const auto *robust = dynamic_cast<const curves::RobustDubinsStateSpace *>(dubins);
                dubins_path = robust != nullptr ? robust->shortestPath(n.state, goal_state) : curves::ompl_compat::dubinsPath(*dubins, n.state, goal_state);
                length = rho * dubins_path.length();
            }
            else
            {
                rs_path = curves::ompl_compat::reedsSheppPath(*rs, n.state, goal_state);
                length = rho * rs_path.length();
            }
            const std::size_t segments =
                std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(length / step - 1e-9)));
            const std::size_t count = segments + 1;
            while (tail_states.size() < count)
                tail_states.push_back(si->allocState());
            tail_view.resize(count);
            tail_view[0] = n.state;
            tail_view[count - 1] = goal_state;
            const auto sampleValid = [&](std::size_t i) {
                bool first = false;
                const double t = static_cast<double>(i) / static_cast<double>(segments);
                if (dubins != nullptr)
                    dubins->interpolate(n.state, goal_state, t, first, dubins_path, tail_states[i]);
                else
                    rs->interpolate(n.state, goal_state, t, first, rs_path, tail_states[i]);
                tail_view[i] = tail_states[i];
                return si->isValid(tail_states[i]);
            };
            constexpr std::size_t kStride = 8;
            for (std::size_t i = kStride; i < segments; i += kStride)
                if (!sampleValid(i))
                    return;
            for (std::size_t i = 1; i < segments; ++i)
                if (i % kStride != 0 && !sampleValid(i))
                    return;
            tail_scratch.resize(count);
            for (std::size_t i = 0; i < count; ++i)
                tail_scratch[i] = curves::PlanarCurveModel::pose(tail_view[i]);
            // Cost first (cheap with the objective's field), and the motions checked only for a connection
            // that offer() would keep: the same outcome as checking first.
            // With the field, a piece (a sub-curve of the connection, which is the space's curve between
            // its ends) costs the field's integral along the connection's own samples at the integration
            // step, as motionCost() samples the piece (PlanarCostField.h).
            const bool field_cost = !field->empty() && analytic.kind() == curve.kind();
            double cost = n.g;
            bool have_direction = n.moved;
            bool direction = n.reverse;
            for (std::size_t i = 1; i < count; ++i)
            {
                bool reverse = false;
                double motion = 0.0;
                if (field_cost)
                {
                    const double piece_length = length / static_cast<double>(segments);
                    const auto samples = static_cast<std::size_t>(
                        std::max(1.0, std::ceil(piece_length / field->integration_step - 1e-9)));
                    double chords = 0.0;
                    double integral = 0.0;
                    curves::Pose2D previous = tail_scratch[i - 1];
                    for (std::size_t j = 1; j <= samples; ++j)
                    {
                        curves::Pose2D at = tail_scratch[i];
                        if (j < samples)
                        {
                            bool first = false;
                            const double t = (static_cast<double>(i - 1) + static_cast<double>(j) / samples) /
                                             static_cast<double>(segments);
                            if (dubins != nullptr)
                                dubins->interpolate(n.state, goal_state, t, first, dubins_path, cost_probe);
                            else
                                rs->interpolate(n.state, goal_state, t, first, rs_path, cost_probe);
                            at = curves::PlanarCurveModel::pose(cost_probe);
                        }
                        chords += std::hypot(at.x - previous.x, at.y - previous.y);
                        integral += curves::segmentIntegral(*field, previous.x, previous.y, at.x, at.y);
                        previous = at;
                    }
                    motion = chords > 0.0 ? integral * (piece_length / chords) : 0.0;
                }
                else
                    motion = opt->motionCost(tail_view[i - 1], tail_view[i]).value();
                const double c = pieceCost(tail_view[i - 1], tail_view[i], reverse, non_straight, reverse_pen, motion);
                cost = opt->combineCosts(ob::Cost(cost), ob::Cost(c)).value();
                if (have_direction && reverse != direction && change_pen > 0.0)
                    cost = opt->combineCosts(ob::Cost(cost), ob::Cost(change_pen)).value();
                have_direction = true;
                direction = reverse;
            }
            if (have_best && !better(cost, best_cost))
                return;
            for (std::size_t i = 1; i < count; ++i)
                if (!si->checkMotion(tail_view[i - 1], tail_view[i]))
                    return;
            offer(idx, cost, &tail_scratch);
        }

        // ---- setup() ----

        /// Takes the objective's field; null or malformed (a cell count that is not size_x x size_y) reads as
        /// none.
        void useField(std::shared_ptr<const curves::PlanarCostField> source_field)
        {
            const bool usable =
                source_field != nullptr &&
                (source_field->empty() || source_field->state_cost.size() == static_cast<std::size_t>(source_field->size_x) *
                                                                                static_cast<std::size_t>(source_field->size_y));
            field = usable ? std::move(source_field) : std::make_shared<const curves::PlanarCostField>();
        }

        /// Builds the 2D heuristic on `grid` (null: none), unless it is built on this very grid already.
        void useObstacleGrid(std::shared_ptr<const curves::PlanarCostGrid> grid, unsigned downsample)
        {
            if (grid == nullptr)
                grid = std::make_shared<const curves::PlanarCostGrid>();
            if (grid == obstacle_grid && downsample == obstacle_downsample)
                return;
            obstacle.setGrid(*grid, downsample);
            obstacle_grid = std::move(grid);
            obstacle_downsample = downsample;
        }

        /// The fast paths: the objective's cost field and the motion validator's sampling (PlanarCostField.h),
        /// and the curve-length table of the heuristic.
        void configureFastPaths(bool use_primitive_tables, bool use_curve_length_table)
        {
            const auto *field_source =
                use_primitive_tables ? dynamic_cast<const curves::PlanarCostFieldSource *>(opt.get()) : nullptr;
            field_stale = false;
            field_from_source = field_source != nullptr;
            useField(field_source != nullptr ? field_source->planarCostField() : nullptr);
            const auto *sampling = use_primitive_tables
                                       ? dynamic_cast<const curves::PlanarMotionSampling *>(si->getMotionValidator().get())
                                       : nullptr;
            fast_check = sampling != nullptr && sampling->checkStep() > 0.0 && sampling->checkYawStep() > 0.0;
            check_step = fast_check ? sampling->checkStep() : 0.0;
            check_yaw_step = fast_check ? sampling->checkYawStep() : 0.0;

            // The table serves the heuristic's curve term only on the field path (there it is min_state_cost x
            // the curve length).
            if (use_curve_length_table && !field->empty())
                curve_table.configure(curve, cell, bins);
            else
                curve_table.reset();
        }

        /// The analytic connections' curves: SE2 -> the Dubins curve of the turning radius; Dubins -> the
        /// space's; Reeds-Shepp -> the space's and, when `reversing_penalised`, the forward Dubins curve too.
        void configureAnalyticCurves(bool reversing_penalised)
        {
            analytic_curves.clear();
            dubins_space.reset();
            if (curve.kind() != curves::CurveKind::Straight)
                analytic_curves.push_back(std::make_unique<curves::PlanarCurveModel>(curve.space()));
            if (curve.kind() == curves::CurveKind::Straight ||
                (curve.kind() == curves::CurveKind::ReedsShepp && reversing_penalised))
            {
                dubins_space = std::make_shared<curves::RobustDubinsStateSpace>(radius);
                analytic_curves.push_back(std::make_unique<curves::PlanarCurveModel>(dubins_space));
            }
        }

        // ---- one solve() ----

        /// What one solve() searches for, and the search's state beyond the nodes and the heap.
        struct Search
        {
            const ob::Goal *goal = nullptr;
            const ob::GoalRegion *goal_region = nullptr;
            const ob::GoalState *plain_goal = nullptr;  // exactly an ob::GoalState: Euclidean pre-check (solve())
            curves::Pose2D plain_goal_pose;
            double non_straight = 1.0;
            double reverse_pen = 1.0;
            double change_pen = 0.0;
            double analytic_spacing = 0.0;  // [m] analytic_expansion_ratio x cell
            ob::State *scratch = nullptr;   // the child being generated
            ob::State *probe = nullptr;     // intermediate poses of precomputed primitive checks
            int approx_node = 0;            // closest to the goal so far
            double approx_metric = kInf;
            std::size_t since_analytic = std::numeric_limits<std::size_t>::max() / 2;
            bool solved = false;  // a goal entry was popped
        };

        /// Takes the goal pose and starts the 2D heuristic's search at it.
        void startHeuristics(bool use_obstacle_heuristic, const std::string &name)
        {
            goal_pose = goal_state != nullptr ? curves::PlanarCurveModel::pose(goal_state) : curves::Pose2D{};
            goal_trig = {goal_pose.x, goal_pose.y, goal_pose.yaw, std::cos(goal_pose.yaw), std::sin(goal_pose.yaw)};
            obstacle_active = false;
            if (use_obstacle_heuristic && goal_state != nullptr && !obstacle.empty() && !obstacle.allZero())
            {
                const curves::Pose2D s0 = curves::PlanarCurveModel::pose(starts.front());
                obstacle_active = obstacle.reset(goal_pose.x, goal_pose.y, s0.x, s0.y);
                if (!obstacle_active)
                    OMPL_DEBUG("%s: the goal lies outside the cost grid or in a blocked cell; no 2D heuristic",
                               name.c_str());
            }
        }

        /// One root per start state within the bounds, with its primitive tables. False when there is none.
        bool seedRoots(const ob::PlannerTerminationCondition &ptc)
        {
            detail::PrimitiveTables::Config table_config;
            table_config.kind = curve.kind();
            table_config.space_radius = curve.turningRadius();
            table_config.cost_step = field->empty() ? 0.0 : field->integration_step;
            table_config.check_step = check_step;
            table_config.check_yaw_step = check_yaw_step;
            const bool use_tables = table_config.cost_step > 0.0 || table_config.check_step > 0.0;
            for (const ob::State *start : starts)
            {
                const curves::Pose2D p = curves::PlanarCurveModel::pose(start);
                if (!inBounds(p.x, p.y))
                    continue;
                const int root = static_cast<int>(tables.size());
                tables.emplace_back();
                prims.tabulate(p.yaw, tables.back());
                prim_tables.emplace_back();
                if (use_tables)
                    prim_tables.back().build(prims, p.yaw, table_config);
                root_yaw.push_back(p.yaw);
                const double turns = std::floor(curves::wrapAngle(p.yaw) / bin_size + 0.5);
                root_bin.push_back(((static_cast<int>(turns) % bins) + bins) % bins);
                const std::int64_t cell_index = cellOf(p.x, p.y, headingBin(root, 0));
                if (index.find(cell_index) >= 0)
                    continue;
                Node n;
                n.x = p.x;
                n.y = p.y;
                n.state = take();
                si->copyState(n.state, start);
                n.root = root;
                n.g = opt->identityCost().value();
                n.h = heuristic(n.state, n.x, n.y, n.far, ptc);
                n.key = keyOf(n.g, n.h);
                const int idx = static_cast<int>(nodes.size());
                nodes.push_back(n);
                index.insert(cell_index, idx);
                push({n.key, n.h, idx, n.far});
            }
            return !nodes.empty();
        }

        /// Pops and expands until a goal entry is popped, the heap runs dry or `ptc` says stop (checked every
        /// 8 expansions).
        void search(Search &s, const ob::PlannerTerminationCondition &ptc)
        {
            s.scratch = take();
            s.probe = take();
            std::size_t iteration = 0;
            while (true)
            {
                if ((iteration++ & 7U) == 0 && ptc())
                    break;
                if (heap.empty())
                    break;
                const HeapEntry entry = pop();
                if (entry.node < 0)
                {
                    s.solved = true;
                    break;
                }
                Node &popped = nodes[static_cast<std::size_t>(entry.node)];
                if (popped.closed || entry.key != popped.key)
                    continue;
                popped.closed = true;
                ++expanded;
                if (reachesGoal(s, entry.node))
                    continue;
                connectAnalytically(s, entry.node);
                expand(s, entry.node, ptc);
            }
            heuristic_cells = obstacle_active ? obstacle.settledCount() : 0;
        }

        /// A lower bound [m] of the space's distance() from node `n` to a plain goal state: the Euclidean
        /// distance and, for Dubins / Reeds-Shepp curves, the turning radius times the heading change (a curve
        /// of curvature <= 1 / r turns at most 1 / r per metre).
        double plainGoalDistanceLowerBound(const Search &s, const Node &n) const
        {
            double lower = std::hypot(n.x - s.plain_goal_pose.x, n.y - s.plain_goal_pose.y);
            if (curve.kind() != curves::CurveKind::Straight)
            {
                const double yaw = root_yaw[static_cast<std::size_t>(n.root)] + n.k * bin_size;
                lower = std::max(lower, radius * std::abs(curves::wrapAngle(yaw - s.plain_goal_pose.yaw)) * (1.0 - 1e-9));
            }
            return lower;
        }

        /// Checks node `idx` against the goal (offering it when it satisfies it) and tracks the closest node.
        /// For a plain goal state the curve is solved only where the lower bound is within the threshold; the
        /// closest node is then found after the search, and only if there is no exact solution
        /// (closestToPlainGoal()): solving a curve for every expanded node was ~1/8 of a car query's time.
        bool reachesGoal(Search &s, int idx)
        {
            const Node &n = nodes[static_cast<std::size_t>(idx)];
            double distance = kInf;
            bool satisfied = false;
            if (s.plain_goal != nullptr)
            {
                if (plainGoalDistanceLowerBound(s, n) <= s.plain_goal->getThreshold())
                    satisfied = s.goal->isSatisfied(n.state, &distance);
            }
            else
            {
                satisfied = s.goal->isSatisfied(n.state, &distance);
                const double metric = s.goal_region != nullptr ? distance : n.h;
                if (metric < s.approx_metric)
                {
                    s.approx_metric = metric;
                    s.approx_node = idx;
                }
            }
            if (satisfied)
                offer(idx, n.g, nullptr);
            return satisfied;
        }

        /// The expanded node closest to a plain goal state by the space's distance(), visiting the nodes in
        /// the order of their lower bounds and stopping where the bound reaches the best distance.
        void closestToPlainGoal(Search &s)
        {
            std::vector<std::pair<double, int>> candidates;
            for (std::size_t i = 0; i < nodes.size(); ++i)
                if (nodes[i].closed || i == 0)
                    candidates.emplace_back(plainGoalDistanceLowerBound(s, nodes[i]), static_cast<int>(i));
            std::sort(candidates.begin(), candidates.end());
            for (const auto &[lower, idx] : candidates)
            {
                if (!(lower < s.approx_metric))
                    break;
                const double d = s.plain_goal->distanceGoal(nodes[static_cast<std::size_t>(idx)].state);
                if (d < s.approx_metric)
                {
                    s.approx_metric = d;
                    s.approx_node = idx;
                }
            }
        }

        /// The analytic expansion, every max(1, floor(d / spacing)) expansions (d the node's distance to the
        /// goal), where it can still beat the best connection.
        void connectAnalytically(Search &s, int idx)
        {
            if (goal_state == nullptr)
                return;
            const Node &n = nodes[static_cast<std::size_t>(idx)];
            const double d = std::hypot(goal_pose.x - n.x, goal_pose.y - n.y);
            const auto interval = static_cast<std::size_t>(std::max(1.0, std::floor(d / s.analytic_spacing)));
            if (++s.since_analytic < interval)
                return;
            s.since_analytic = 0;
            const double bound = opt->combineCosts(ob::Cost(n.g), ob::Cost(n.h)).value();
            if (!n.far && (!have_best || better(bound, best_cost)))
                tryAnalytic(idx, s.non_straight, s.reverse_pen, s.change_pen);
        }

        /// Generates the children of node `idx` by every primitive and opens or improves their cells.
        void expand(Search &s, int idx, const ob::PlannerTerminationCondition &ptc)
        {
            const Node parent = nodes[static_cast<std::size_t>(idx)];  // a copy: nodes may grow below
            const std::size_t primitive_count = prims.size();
            const std::vector<detail::MotionPrimitive> &primitives = prims.primitives();
            const detail::PrimitiveDelta *deltas =
                tables[static_cast<std::size_t>(parent.root)].data() + static_cast<std::size_t>(parent.k) * primitive_count;
            const double yaw0 = root_yaw[static_cast<std::size_t>(parent.root)];
            const detail::PrimitiveTables &fast = prim_tables[static_cast<std::size_t>(parent.root)];
            const double parent_yaw = yaw0 + parent.k * bin_size;
            for (std::size_t p = 0; p < primitive_count; ++p)
            {
                const detail::MotionPrimitive &m = primitives[p];
                const double x = parent.x + deltas[p].dx;
                const double y = parent.y + deltas[p].dy;
                if (!inBounds(x, y))
                    continue;
                const int k = (((parent.k + m.bins) % bins) + bins) % bins;
                const std::int64_t cell_index = cellOf(x, y, headingBin(parent.root, k));
                const int existing = index.find(cell_index);
                if (existing >= 0 && nodes[static_cast<std::size_t>(existing)].closed)
                    continue;
                curves::setPose(s.scratch, x, y, yaw0 + k * bin_size);
                // Cheap rejections first: the end state, then the cost, then (only for an improvement) the
                // motion, whose check (by the space information's motion validator) is the expensive one.
                // (Deferring the motion check and heuristic until a child is popped was measured slower:
                // most children are popped, and each then costs two heap operations.)
                if (!si->isValid(s.scratch))
                    continue;
                double c = !field->empty() && fast.hasCost(p) ? fast.cost(*field, parent.x, parent.y, parent.k, p)
                                                             : opt->motionCost(parent.state, s.scratch).value();
                if (m.turn)
                    c *= s.non_straight;
                if (m.reverse)
                    c *= s.reverse_pen;
                if (parent.moved && parent.reverse != m.reverse && s.change_pen > 0.0)
                    c = opt->combineCosts(ob::Cost(c), ob::Cost(s.change_pen)).value();
                const double g = opt->combineCosts(ob::Cost(parent.g), ob::Cost(c)).value();
                if (existing >= 0 && !better(g, nodes[static_cast<std::size_t>(existing)].g))
                    continue;
                if (fast_check && fast.hasCheck(p))
                {
                    // The motion validator's own poses (PlanarMotionSampling); the last is the end, checked.
                    std::size_t count = 0;
                    const detail::PoseOffset *poses = fast.checkPoses(parent.k, p, count);
                    bool valid = true;
                    for (std::size_t i = 0; valid && i + 1 < count; ++i)
                    {
                        curves::setPose(s.probe, parent.x + poses[i].dx, parent.y + poses[i].dy,
                                        parent_yaw + poses[i].dyaw);
                        valid = si->isValid(s.probe);
                    }
                    if (!valid)
                        continue;
                }
                else if (!si->checkMotion(parent.state, s.scratch))
                    continue;
                bool far = false;
                const double h = heuristic(s.scratch, x, y, far, ptc);
                int child_index = existing;
                if (existing < 0)
                {
                    child_index = static_cast<int>(nodes.size());
                    nodes.emplace_back();
                    nodes.back().state = s.scratch;
                    index.insert(cell_index, child_index);
                    s.scratch = take();
                }
                else
                    std::swap(nodes[static_cast<std::size_t>(existing)].state, s.scratch);
                Node &child = nodes[static_cast<std::size_t>(child_index)];
                child.x = x;
                child.y = y;
                child.g = g;
                child.h = h;
                child.key = keyOf(g, h);
                child.edge = c;
                child.parent = idx;
                child.k = k;
                child.root = parent.root;
                child.reverse = m.reverse;
                child.moved = true;
                child.far = far;
                push({child.key, h, child_index, far});
            }
        }

        /// Adds the best connection (exact) or the closest node (approximate) to `pdef`.
        ob::PlannerStatus publish(Search &s, ob::ProblemDefinition &pdef, const std::string &name)
        {
            if (have_best)
            {
                pdef.addSolutionPath(buildPath(best_node, best_tail), false, 0.0, name);
                OMPL_INFORM("%s: %s solution of cost %g after %zu expansions (%zu heuristic cells; curve-length "
                            "table: %zu solved of %zu asked since setup)",
                            name.c_str(), s.solved ? "accepted" : "best (search stopped)", best_cost, expanded,
                            heuristic_cells, curve_table.solvedCount(), curve_table.askedCount());
                return ob::PlannerStatus::EXACT_SOLUTION;
            }
            if (s.plain_goal != nullptr && !nodes.empty())
                closestToPlainGoal(s);
            double difference = s.approx_metric;
            if (!std::isfinite(difference))
                s.goal->isSatisfied(nodes[static_cast<std::size_t>(s.approx_node)].state, &difference);
            pdef.addSolutionPath(buildPath(s.approx_node, {}), true, difference, name);
            OMPL_INFORM("%s: approximate solution (goal distance %g) after %zu expansions", name.c_str(), difference,
                        expanded);
            return ob::PlannerStatus::APPROXIMATE_SOLUTION;
        }

        std::shared_ptr<og::PathGeometric> buildPath(int node, const std::vector<curves::Pose2D> &tail)
        {
            std::vector<int> chain;
            for (int i = node; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent)
                chain.push_back(i);
            auto path = std::make_shared<og::PathGeometric>(si_ptr);
            for (auto it = chain.rbegin(); it != chain.rend(); ++it)
                path->append(nodes[static_cast<std::size_t>(*it)].state);
            if (!tail.empty())
            {
                ob::State *work = si->allocState();
                for (std::size_t i = 1; i + 1 < tail.size(); ++i)
                {
                    curves::setPose(work, tail[i].x, tail[i].y, tail[i].yaw);
                    path->append(work);
                }
                si->freeState(work);
                path->append(goal_state);
            }
            last_path = path;
            last_path_node = node;
            last_tail = tail.empty() ? 0 : tail.size() - 1;
            return path;
        }
    };

    HybridAStar::HybridAStar(const ob::SpaceInformationPtr &si) : ob::Planner(si, "HybridAStar")
    {
        if (!isSE2Type(si->getStateSpace()))
            throw ompl::Exception("HybridAStar: the state space '" + si->getStateSpace()->getName() +
                                  "' is not an SE2, Dubins or Reeds-Shepp space");
        impl_ = std::make_unique<Impl>(si);

        specs_.approximateSolutions = true;
        specs_.optimizingPaths = true;
        specs_.directed = true;
        specs_.multithreaded = false;
        specs_.canReportIntermediateSolutions = false;
        specs_.recognizedGoal = ob::GOAL_ANY;

        declareParam<double>("cell_size", this, &HybridAStar::setCellSize, &HybridAStar::getCellSize, "0.:0.05:10.");
        declareParam<unsigned int>("heading_bins", this, &HybridAStar::setHeadingBins, &HybridAStar::getHeadingBins,
                                   "8:8:360");
        declareParam<double>("turning_radius", this, &HybridAStar::setTurningRadius, &HybridAStar::getTurningRadius,
                             "0.5:0.5:50.");
        declareParam<unsigned int>("curvature_count", this, &HybridAStar::setCurvatureCount,
                                   &HybridAStar::getCurvatureCount, "1:1:8");
        declareParam<double>("step_length", this, &HybridAStar::setStepLength, &HybridAStar::getStepLength,
                             "0.:0.05:5.");
        declareParam<double>("non_straight_penalty", this, &HybridAStar::setNonStraightPenalty,
                             &HybridAStar::getNonStraightPenalty, "1.:0.05:2.");
        declareParam<double>("reverse_penalty", this, &HybridAStar::setReversePenalty, &HybridAStar::getReversePenalty,
                             "1.:0.5:10.");
        declareParam<double>("direction_change_penalty", this, &HybridAStar::setDirectionChangePenalty,
                             &HybridAStar::getDirectionChangePenalty, "0.:1.:100.");
        declareParam<double>("heuristic_weight", this, &HybridAStar::setHeuristicWeight,
                             &HybridAStar::getHeuristicWeight, "1.:0.1:5.");
        declareParam<double>("acceptance_factor", this, &HybridAStar::setAcceptanceFactor,
                             &HybridAStar::getAcceptanceFactor, "1.:0.05:3.");
        declareParam<bool>("use_obstacle_heuristic", this, &HybridAStar::setUseObstacleHeuristic,
                           &HybridAStar::getUseObstacleHeuristic, "0,1");
        declareParam<unsigned int>("obstacle_heuristic_downsample", this,
                                   &HybridAStar::setObstacleHeuristicDownsample,
                                   &HybridAStar::getObstacleHeuristicDownsample, "1:1:4");
        declareParam<double>("analytic_expansion_ratio", this, &HybridAStar::setAnalyticExpansionRatio,
                             &HybridAStar::getAnalyticExpansionRatio, "0.5:0.5:20.");
        declareParam<bool>("use_primitive_tables", this, &HybridAStar::setUsePrimitiveTables,
                           &HybridAStar::getUsePrimitiveTables, "0,1");
        declareParam<bool>("use_curve_length_table", this, &HybridAStar::setUseCurveLengthTable,
                           &HybridAStar::getUseCurveLengthTable, "0,1");

        addPlannerProgressProperty("expanded nodes INTEGER",
                                   [this] { return std::to_string(impl_->expanded); });
        addPlannerProgressProperty("best cost REAL", [this] {
            return impl_->have_best ? std::to_string(impl_->best_cost) : std::string("inf");
        });
    }

    HybridAStar::~HybridAStar() = default;

    void HybridAStar::invalidateSetup()
    {
        setup_ = false;
    }

    // ---- parameters -------------------------------------------------------------------------------------

    void HybridAStar::setCellSize(double cell_size)
    {
        if (!(cell_size >= 0.0) || !std::isfinite(cell_size))
        {
            OMPL_ERROR("%s: cell_size must be >= 0 m (0 = automatic), got %g; keeping %g", getName().c_str(),
                       cell_size, cell_size_);
            return;
        }
        cell_size_ = cell_size;
        invalidateSetup();
    }

    void HybridAStar::setHeadingBins(unsigned int bins)
    {
        if (bins < 4 || bins > 1440)
        {
            OMPL_ERROR("%s: heading_bins must be in 4..1440, got %u; keeping %u", getName().c_str(), bins,
                       heading_bins_);
            return;
        }
        heading_bins_ = bins;
        invalidateSetup();
    }

    void HybridAStar::setTurningRadius(double radius)
    {
        if (!(radius > 0.0) || !std::isfinite(radius))
        {
            OMPL_ERROR("%s: turning_radius must be > 0 m, got %g; keeping %g", getName().c_str(), radius,
                       turning_radius_);
            return;
        }
        const curves::PlanarCurveModel &curve = impl_->curve;
        if (curve.kind() != curves::CurveKind::Straight &&
            std::abs(radius - curve.turningRadius()) > 1e-9 * std::max(1.0, radius))
            OMPL_WARN("%s: turning_radius %g m differs from the %s space's %g m; the space's radius is used",
                      getName().c_str(), radius,
                      curve.kind() == curves::CurveKind::Dubins ? "Dubins" : "Reeds-Shepp", curve.turningRadius());
        turning_radius_ = radius;
        invalidateSetup();
    }

    void HybridAStar::setCurvatureCount(unsigned int count)
    {
        if (count < 1 || count > 16)
        {
            OMPL_ERROR("%s: curvature_count must be in 1..16, got %u; keeping %u", getName().c_str(), count,
                       curvature_count_);
            return;
        }
        curvature_count_ = count;
        invalidateSetup();
    }

    void HybridAStar::setStepLength(double step)
    {
        if (!(step >= 0.0) || !std::isfinite(step))
        {
            OMPL_ERROR("%s: step_length must be >= 0 m (0 = automatic), got %g; keeping %g", getName().c_str(),
                       step, step_length_);
            return;
        }
        step_length_ = step;
        invalidateSetup();
    }

    void HybridAStar::setNonStraightPenalty(double penalty)
    {
        if (!(penalty >= 1.0) || !std::isfinite(penalty))
        {
            OMPL_ERROR("%s: non_straight_penalty must be >= 1, got %g; keeping %g", getName().c_str(), penalty,
                       non_straight_penalty_);
            return;
        }
        non_straight_penalty_ = penalty;
    }

    void HybridAStar::setReversePenalty(double penalty)
    {
        if (!(penalty >= 1.0) || !std::isfinite(penalty))
        {
            OMPL_ERROR("%s: reverse_penalty must be >= 1, got %g; keeping %g", getName().c_str(), penalty,
                       reverse_penalty_);
            return;
        }
        reverse_penalty_ = penalty;
        invalidateSetup();  // decides whether Reeds-Shepp also tries forward-only analytic connections
    }

    void HybridAStar::setDirectionChangePenalty(double penalty)
    {
        if (!(penalty >= 0.0) || !std::isfinite(penalty))
        {
            OMPL_ERROR("%s: direction_change_penalty must be >= 0, got %g; keeping %g", getName().c_str(), penalty,
                       direction_change_penalty_);
            return;
        }
        direction_change_penalty_ = penalty;
        invalidateSetup();
    }

    void HybridAStar::setHeuristicWeight(double weight)
    {
        if (!(weight >= 1.0) || !std::isfinite(weight))
        {
            OMPL_ERROR("%s: heuristic_weight must be >= 1, got %g; keeping %g", getName().c_str(), weight,
                       heuristic_weight_);
            return;
        }
        heuristic_weight_ = weight;
    }

    void HybridAStar::setAcceptanceFactor(double factor)
    {
        if (!(factor >= 1.0) || !std::isfinite(factor))
        {
            OMPL_ERROR("%s: acceptance_factor must be >= 1, got %g; keeping %g", getName().c_str(), factor,
                       acceptance_factor_);
            return;
        }
        acceptance_factor_ = factor;
    }

    void HybridAStar::setUseObstacleHeuristic(bool use)
    {
        use_obstacle_heuristic_ = use;
        invalidateSetup();
    }

    void HybridAStar::setObstacleHeuristicDownsample(unsigned int factor)
    {
        if (factor < 1 || factor > 8)
        {
            OMPL_ERROR("%s: obstacle_heuristic_downsample must be in 1..8, got %u; keeping %u", getName().c_str(),
                       factor, obstacle_heuristic_downsample_);
            return;
        }
        obstacle_heuristic_downsample_ = factor;
        invalidateSetup();
    }

    void HybridAStar::setAnalyticExpansionRatio(double ratio)
    {
        if (!(ratio > 0.0) || !std::isfinite(ratio))
        {
            OMPL_ERROR("%s: analytic_expansion_ratio must be > 0, got %g; keeping %g", getName().c_str(), ratio,
                       analytic_expansion_ratio_);
            return;
        }
        analytic_expansion_ratio_ = ratio;
    }

    void HybridAStar::setUsePrimitiveTables(bool use)
    {
        use_primitive_tables_ = use;
        invalidateSetup();
    }

    void HybridAStar::setUseCurveLengthTable(bool use)
    {
        use_curve_length_table_ = use;
        invalidateSetup();
    }

    std::size_t HybridAStar::expandedNodeCount() const
    {
        return impl_->expanded;
    }

    std::size_t HybridAStar::heuristicCellCount() const
    {
        return impl_->heuristic_cells;
    }

    std::size_t HybridAStar::curveLengthTableSolvedCount() const
    {
        return impl_->curve_table.solvedCount();
    }

    double HybridAStar::effectiveCellSize() const
    {
        return impl_->configured ? impl_->cell : 0.0;
    }

    double HybridAStar::effectiveTurningRadius() const
    {
        return impl_->configured ? impl_->radius : 0.0;
    }

    double HybridAStar::effectiveStepLength() const
    {
        return impl_->configured ? impl_->step : 0.0;
    }

    // ---- setup / clear ------------------------------------------------------------------------------------

    namespace
    {
        /// The planar grid of the objective, or stateCost() sampled at the centres of the search cells.
        curves::PlanarCostGrid sampledGrid(const ob::SpaceInformation &si, const ob::OptimizationObjective &opt,
                                           double xmin, double ymin, std::int64_t nx, std::int64_t ny, double cell)
        {
            curves::PlanarCostGrid grid;
            grid.resolution = cell;
            grid.origin_x = xmin;
            grid.origin_y = ymin;
            grid.size_x = static_cast<int>(nx);
            grid.size_y = static_cast<int>(ny);
            grid.min_state_cost.resize(static_cast<std::size_t>(nx * ny));
            ob::State *probe = si.allocState();
            bool any_positive = false;
            for (std::int64_t iy = 0; iy < ny; ++iy)
                for (std::int64_t ix = 0; ix < nx; ++ix)
                {
                    curves::setPose(probe, xmin + (ix + 0.5) * cell, ymin + (iy + 0.5) * cell, 0.0);
                    const double c = opt.stateCost(probe).value();
                    // "Blocking nothing": non-finite or negative samples count as free.
                    const float v = (std::isfinite(c) && c > 0.0) ? static_cast<float>(c) : 0.0F;
                    any_positive = any_positive || v > 0.0F;
                    grid.min_state_cost[static_cast<std::size_t>(iy * nx + ix)] = v;
                }
            si.freeState(probe);
            if (!any_positive)
                return {};
            return grid;
        }
    }  // namespace

    void HybridAStar::setup()
    {
        Planner::setup();
        Impl &im = *impl_;
        im.configured = false;

        if (pdef_)
        {
            if (!pdef_->hasOptimizationObjective())
            {
                OMPL_INFORM("%s: no optimization objective specified; defaulting to path length", getName().c_str());
                pdef_->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si_));
            }
            im.opt = pdef_->getOptimizationObjective();
        }
        else
            im.opt = std::make_shared<ob::PathLengthOptimizationObjective>(si_);

        const ob::RealVectorBounds &bounds = si_->getStateSpace()->as<ob::SE2StateSpace>()->getBounds();
        if (bounds.low.size() < 2 || bounds.high.size() < 2 || !std::isfinite(bounds.low[0]) ||
            !std::isfinite(bounds.low[1]) || !std::isfinite(bounds.high[0]) || !std::isfinite(bounds.high[1]) ||
            !(bounds.high[0] > bounds.low[0]) || !(bounds.high[1] > bounds.low[1]))
        {
            OMPL_ERROR("%s: the SE(2) space needs finite x/y bounds with high > low", getName().c_str());
            setup_ = false;
            return;
        }
        im.xmin = bounds.low[0];
        im.ymin = bounds.low[1];
        im.xmax = bounds.high[0];
        im.ymax = bounds.high[1];

        im.radius = im.curve.kind() == curves::CurveKind::Straight ? turning_radius_ : im.curve.turningRadius();

        const auto *source = dynamic_cast<const curves::PlanarCostGridSource *>(im.opt.get());
        std::shared_ptr<const curves::PlanarCostGrid> grid;
        if (source != nullptr && (use_obstacle_heuristic_ || !(cell_size_ > 0.0)))
            grid = source->planarCostGrid();
        if (cell_size_ > 0.0)
            im.cell = cell_size_;
        else
            im.cell = grid != nullptr && grid->resolution > 0.0 ? grid->resolution : 0.0;
        if (!(im.cell > 0.0))
            im.cell = std::max(im.xmax - im.xmin, im.ymax - im.ymin) / 300.0;

        im.nx = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((im.xmax - im.xmin) / im.cell - 1e-9)));
        im.ny = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((im.ymax - im.ymin) / im.cell - 1e-9)));
        if (im.nx * im.ny > (std::int64_t{1} << 30))
        {
            OMPL_ERROR("%s: %lld x %lld cells of %g m are too many; set a larger cell_size", getName().c_str(),
                       static_cast<long long>(im.nx), static_cast<long long>(im.ny), im.cell);
            setup_ = false;
            return;
        }
        im.bins = static_cast<int>(heading_bins_);
        im.bin_size = 2.0 * M_PI / heading_bins_;

        const double min_step = std::sqrt(2.0) * im.cell * (1.0 + 1e-4);
        im.step = min_step;
        if (step_length_ > 0.0)
        {
            if (step_length_ < min_step)
                OMPL_WARN("%s: step_length %g m does not leave a %g m cell; using %g m", getName().c_str(),
                          step_length_, im.cell, min_step);
            im.step = std::max(step_length_, min_step);
        }
        if (!im.prims.build(im.step, im.radius, curvature_count_, heading_bins_,
                            im.curve.kind() == curves::CurveKind::ReedsShepp))
            OMPL_WARN("%s: turning radius %g m is small for steps of %g m; arcs become half turns", getName().c_str(),
                      im.radius, im.step);
        im.index.configure(im.nx * im.ny * im.bins);

        im.grid_from_source = source != nullptr;
        im.grid_stale = false;
        if (use_obstacle_heuristic_ && source == nullptr)
            grid = std::make_shared<const curves::PlanarCostGrid>(
                sampledGrid(*si_, *im.opt, im.xmin, im.ymin, im.nx, im.ny, im.cell));
        im.useObstacleGrid(use_obstacle_heuristic_ ? grid : nullptr, obstacle_heuristic_downsample_);

        im.configureFastPaths(use_primitive_tables_, use_curve_length_table_);
        im.configureAnalyticCurves(reverse_penalty_ > 1.0 || direction_change_penalty_ > 0.0);
        im.configured = true;
    }

    void HybridAStar::clear()
    {
        Planner::clear();
        impl_->resetSearch();
        impl_->freeProblemStates();
        impl_->pdef_seen.reset();
        impl_->grid_stale = impl_->grid_from_source;
        impl_->field_stale = impl_->field_from_source;
    }

    // ---- solve ----------------------------------------------------------------------------------------------

    ob::PlannerStatus HybridAStar::solve(const ob::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        Impl &im = *impl_;
        if (pdef_->getOptimizationObjective() != im.opt || !im.configured)
        {
            setup_ = false;  // re-derive silently (Planner::setup() warns when called twice)
            setup();
        }
        if (!im.configured)
            return ob::PlannerStatus::ABORT;
        if (im.grid_stale)
        {
            if (const auto *source = dynamic_cast<const curves::PlanarCostGridSource *>(im.opt.get()))
                im.useObstacleGrid(source->planarCostGrid(), obstacle_heuristic_downsample_);
            im.grid_stale = false;
        }
        if (im.field_stale)
        {
            if (const auto *source = dynamic_cast<const curves::PlanarCostFieldSource *>(im.opt.get()))
                im.useField(source->planarCostField());
            im.field_stale = false;
        }

        if (im.pdef_seen.lock() != pdef_)
        {
            im.freeProblemStates();
            im.pdef_seen = pdef_;
        }
        while (const ob::State *st = pis_.nextStart())
            im.starts.push_back(si_->cloneState(st));
        if (im.starts.empty())
        {
            OMPL_ERROR("%s: there are no valid start states", getName().c_str());
            return ob::PlannerStatus::INVALID_START;
        }
        const ob::Goal *goal = pdef_->getGoal().get();
        const auto *sampleable = dynamic_cast<const ob::GoalSampleableRegion *>(goal);
        if (im.goal_state == nullptr && sampleable != nullptr && sampleable->canSample())
        {
            const ob::State *g = pis_.nextGoal(ptc);
            if (g == nullptr)
            {
                OMPL_ERROR("%s: no valid goal state could be sampled", getName().c_str());
                return ob::PlannerStatus::INVALID_GOAL;
            }
            im.goal_state = si_->cloneState(g);
        }
        Impl::Search search;
        search.goal = goal;
        search.goal_region = dynamic_cast<const ob::GoalRegion *>(goal);
        // An ob::GoalState (exactly that class) is satisfied within its threshold of the space's distance,
        // which for SE2 / Dubins / Reeds-Shepp spaces is never below the Euclidean distance: reachesGoal()
        // solves the curve only where that lower bound is within the threshold, and closestToPlainGoal() finds
        // the approximate solution's node after the search.
        // (An SE2StateSpace's distance is the R2 distance times its subspace weight plus the weighted SO(2)
        // distance: a lower bound only while that weight is at least 1, OMPL's default.)
        const bool distance_above_euclidean =
            im.curve.kind() != curves::CurveKind::Straight ||
            si_->getStateSpace()->as<ob::CompoundStateSpace>()->getSubspaceWeight(0) >= 1.0;
        if (distance_above_euclidean && goal != nullptr && typeid(*goal) == typeid(ob::GoalState))
        {
            search.plain_goal = static_cast<const ob::GoalState *>(goal);
            search.plain_goal_pose = curves::PlanarCurveModel::pose(search.plain_goal->getState());
        }
        search.non_straight = non_straight_penalty_;
        search.reverse_pen = reverse_penalty_;
        search.change_pen = direction_change_penalty_;
        search.analytic_spacing = analytic_expansion_ratio_ * im.cell;

        im.resetSearch();
        im.weight = heuristic_weight_;
        im.acceptance = acceptance_factor_;
        im.startHeuristics(use_obstacle_heuristic_, getName());
        OMPL_INFORM("%s: planning on %lld x %lld x %d cells of %g m, turning radius %g m, step %g m",
                    getName().c_str(), static_cast<long long>(im.nx), static_cast<long long>(im.ny), im.bins, im.cell,
                    im.radius, im.step);
        if (!im.seedRoots(ptc))
        {
            OMPL_ERROR("%s: no start state lies within the space's bounds", getName().c_str());
            return ob::PlannerStatus::INVALID_START;
        }
        im.search(search, ptc);
        return im.publish(search, *pdef_, getName());
    }

    void HybridAStar::getPlannerData(ob::PlannerData &data) const
    {
        Planner::getPlannerData(data);
        const Impl &im = *impl_;
        for (const Node &n : im.nodes)
        {
            if (n.parent < 0)
                data.addStartVertex(ob::PlannerDataVertex(n.state));
            else
                data.addEdge(ob::PlannerDataVertex(im.nodes[static_cast<std::size_t>(n.parent)].state),
                             ob::PlannerDataVertex(n.state), ob::PlannerDataEdge(), ob::Cost(n.edge));
        }
        if (im.last_path && im.have_best && im.last_path_node >= 0)
        {
            const ob::State *node_state = im.nodes[static_cast<std::size_t>(im.last_path_node)].state;
            if (im.last_tail == 0)
                data.addGoalVertex(ob::PlannerDataVertex(node_state));
            else
            {
                // The analytic tail: the path's own states after the node it starts from.
                const std::vector<ob::State *> &states = im.last_path->getStates();
                const std::size_t first_tail = states.size() - im.last_tail;
                for (std::size_t i = first_tail; i < states.size(); ++i)
                    data.addEdge(ob::PlannerDataVertex(i == first_tail ? node_state : states[i - 1]),
                                 ob::PlannerDataVertex(states[i]));
                data.addGoalVertex(ob::PlannerDataVertex(states.back()));
            }
        }
    }
}  // namespace trav::planners
