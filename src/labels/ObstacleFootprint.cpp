#include "ObstacleFootprint.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <optional>

namespace trav::labels::detail
{
    namespace
    {
        /// A line through `centre` along the unit `direction`; `normal` is the unit normal pointing away from
        /// the sensor.
        struct SurfaceLine
        {
            Eigen::Vector2d centre;
            Eigen::Vector2d direction;
            Eigen::Vector2d normal;
            double first = 0.0;  ///< the extent of the fitted feet along `direction`, from `centre` [m]
            double last = 0.0;
        };

        /// The indices of the confirmed feet, sorted by cell, and where each cell's run begins.
        class FeetByCell
        {
        public:
            FeetByCell(const ConfirmedFeet &confirmed, int cell_count) : begin_(static_cast<std::size_t>(cell_count) + 1, 0)
            {
                for (std::size_t i = 0; i < confirmed.feet.size(); ++i)
                    if (confirmed.confirmed[static_cast<std::size_t>(confirmed.cells[i])])
                        ++begin_[static_cast<std::size_t>(confirmed.cells[i]) + 1];
                for (std::size_t cell = 1; cell < begin_.size(); ++cell)
                    begin_[cell] += begin_[cell - 1];
                order_.resize(begin_.back());
                std::vector<std::size_t> next(begin_.begin(), begin_.end() - 1);
                for (std::size_t i = 0; i < confirmed.feet.size(); ++i)
                    if (confirmed.confirmed[static_cast<std::size_t>(confirmed.cells[i])])
                        order_[next[static_cast<std::size_t>(confirmed.cells[i])]++] = i;
            }
            /// The feet of `cell`: indices order()[begin(cell)] .. order()[end(cell) - 1].
            std::size_t begin(int cell) const
            {
                return begin_[static_cast<std::size_t>(cell)];
            }
            std::size_t end(int cell) const
            {
                return begin_[static_cast<std::size_t>(cell) + 1];
            }
            std::size_t at(std::size_t position) const
            {
                return order_[position];
            }

        private:
            std::vector<std::size_t> begin_;
            std::vector<std::size_t> order_;
        };

        bool nearConfirmed(int row, int col, const std::vector<bool> &confirmed, const LabelGrid &grid)
        {
            for (int dr = -1; dr <= 1; ++dr)
                for (int dc = -1; dc <= 1; ++dc)
                {
                    const BevCell neighbour{row + dr, col + dc};
                    if (grid.contains(neighbour) &&
                        confirmed[static_cast<std::size_t>(neighbour.row * grid.cells() + neighbour.col)])
                        return true;
                }
            return false;
        }

        /// Whether `centre` lies inside the convex hull of `feet` by at least `margin` [m]: the hull's support
        /// max_f (f - centre) . u reaches `margin` in each of kDirections directions u. Between two sampled
        /// directions the support can drop by at most |f - centre| * 2 sin(pi / kDirections), so a margin above
        /// that (0.02 m for feet within 0.2 m) keeps the test on the safe side.
        bool enclosedByFeet(const Eigen::Vector2d &centre, const std::vector<Eigen::Vector2d> &feet, double margin)
        {
            constexpr int kDirections = 32;
            constexpr double kPi = 3.14159265358979323846;
            if (feet.size() < 3)
                return false;
            for (int k = 0; k < kDirections; ++k)
            {
                const double angle = 2.0 * kPi * k / kDirections;
                const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
                double support = -1e300;
                for (const Eigen::Vector2d &foot : feet)
                    support = std::max(support, (foot - centre).dot(u));
                if (support < margin)
                    return false;
            }
            return true;
        }

        std::vector<Eigen::Vector2d> feetNear(const Eigen::Vector2d &centre, int row, int col, const ConfirmedFeet &confirmed,
                                              const FeetByCell &by_cell, double radius, const LabelGrid &grid)
        {
            const int reach = static_cast<int>(std::ceil(radius / grid.resolution()));
            std::vector<Eigen::Vector2d> near;
            for (int r = row - reach; r <= row + reach; ++r)
                for (int c = col - reach; c <= col + reach; ++c)
                {
                    if (!grid.contains(BevCell{r, c}))
                        continue;
                    const int cell = r * grid.cells() + c;
                    for (std::size_t k = by_cell.begin(cell); k < by_cell.end(cell); ++k)
                    {
                        const Eigen::Vector2d foot = confirmed.feet[by_cell.at(k)].cast<double>();
                        if ((foot - centre).norm() <= radius)
                            near.push_back(foot);
                    }
                }
            return near;
        }

        /// The thin line the feet lie on, or std::nullopt when they are too few or not thin (a corner, a
        /// volume).
        std::optional<SurfaceLine> fitSurfaceLine(const std::vector<Eigen::Vector2d> &feet,
                                                  const Eigen::Vector2d &sensor_xy, const ObstacleOptions &options)
        {
            if (static_cast<int>(feet.size()) < options.surface_min_points)
                return std::nullopt;
            Eigen::Vector2d mean = Eigen::Vector2d::Zero();
            for (const Eigen::Vector2d &foot : feet)
                mean += foot;
            mean /= static_cast<double>(feet.size());
            Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
            for (const Eigen::Vector2d &foot : feet)
                covariance += (foot - mean) * (foot - mean).transpose();
            covariance /= static_cast<double>(feet.size());
            const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> principal(covariance);
            const double minor = std::max(principal.eigenvalues()(0), 0.0);
            const double major = principal.eigenvalues()(1);
            if (major <= 1e-12 || std::sqrt(minor / major) > options.surface_max_thickness)
                return std::nullopt;
            const Eigen::Vector2d direction = principal.eigenvectors().col(1).normalized();
            Eigen::Vector2d normal(-direction.y(), direction.x());
            if (normal.dot(mean - sensor_xy) < 0.0)
                normal = -normal;
            SurfaceLine line{mean, direction, normal, 0.0, 0.0};
            for (const Eigen::Vector2d &foot : feet)
            {
                const double along = (foot - mean).dot(direction);
                line.first = std::min(line.first, along);
                line.last = std::max(line.last, along);
            }
            return line;
        }

        /// Sets the cells whose centres lie within `radius` [m] of `point` (radius 0: the cell holding it).
        void markCellsNear(cv::Mat &mask, const Eigen::Vector2d &point, double radius, const LabelGrid &grid)
        {
            if (radius <= 0.0)
            {
                if (const std::optional<BevCell> cell = grid.cellOf(point.x(), point.y()))
                    mask.at<std::uint8_t>(cell->row, cell->col) = 255;
                return;
            }
            const Eigen::Vector2d uv = grid.cellCoordinates(point.x(), point.y());
            const double reach = radius / grid.resolution();
            for (int row = static_cast<int>(std::floor(uv.x() - reach)); row <= static_cast<int>(uv.x() + reach); ++row)
                for (int col = static_cast<int>(std::floor(uv.y() - reach)); col <= static_cast<int>(uv.y() + reach); ++col)
                    if (grid.contains(BevCell{row, col}) && (Eigen::Vector2d(row + 0.5, col + 0.5) - uv).norm() <= reach)
                        mask.at<std::uint8_t>(row, col) = 255;
        }

        void labelBehindSurface(cv::Mat &mask, int cell, const SurfaceLine &line, const ConfirmedFeet &confirmed,
                                const FeetByCell &by_cell, const ObstacleOptions &options, const LabelGrid &grid)
        {
            for (std::size_t k = by_cell.begin(cell); k < by_cell.end(cell); ++k)
            {
                const Eigen::Vector2d foot = confirmed.feet[by_cell.at(k)].cast<double>();
                const double along = (foot - line.centre).dot(line.direction);
                // Near the end of the seen surface (a corner, an edge) the obstacle may end: no label there.
                if (along < line.first + options.surface_label_radius || along > line.last - options.surface_label_radius)
                    continue;
                const Eigen::Vector2d on_line = line.centre + along * line.direction;
                markCellsNear(mask, on_line + options.surface_depth * line.normal, options.surface_label_radius, grid);
            }
        }
    }  // namespace

    cv::Mat placeObstacleLabels(const ConfirmedFeet &confirmed, const Eigen::Vector2d &sensor_xy,
                                const ObstacleOptions &options, const LabelGrid &grid)
    {
        cv::Mat mask = grid.makeImage(0);
        const FeetByCell by_cell(confirmed, grid.cells() * grid.cells());
        for (int row = 0; row < grid.cells(); ++row)
            for (int col = 0; col < grid.cells(); ++col)
            {
                if (!nearConfirmed(row, col, confirmed.confirmed, grid))
                    continue;
                const int cell = row * grid.cells() + col;
                const Eigen::Vector2d centre = grid.cellCentre(BevCell{row, col});
                const std::vector<Eigen::Vector2d> enclosing =
                    feetNear(centre, row, col, confirmed, by_cell, options.enclosure_radius, grid);
                if (enclosedByFeet(centre, enclosing, options.enclosure_margin))
                    mask.at<std::uint8_t>(row, col) = 255;
                if (!confirmed.confirmed[static_cast<std::size_t>(cell)])
                    continue;
                const std::vector<Eigen::Vector2d> near =
                    feetNear(centre, row, col, confirmed, by_cell, options.surface_fit_radius, grid);
                if (const std::optional<SurfaceLine> line = fitSurfaceLine(near, sensor_xy, options))
                    labelBehindSurface(mask, cell, *line, confirmed, by_cell, options, grid);
            }
        return mask;
    }
}  // namespace trav::labels::detail
