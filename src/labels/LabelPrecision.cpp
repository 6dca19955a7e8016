#include "trav/labels/LabelPrecision.h"

#include "LabelValues.h"

#include "trav/core/Error.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace trav::labels
{
    namespace
    {
        void requireLabelValues(const cv::Mat &image, const std::string &what)
        {
            if (const std::string problem = detail::firstInvalidLabel(image); !problem.empty())
                throw InputError("score labels: " + what + ": " + problem);
        }

        void requireComparable(const cv::Mat &labels, const cv::Mat &truth)
        {
            if (labels.empty() || labels.type() != CV_8UC1 || truth.type() != CV_8UC1 || labels.size() != truth.size())
                throw InputError("score labels: labels and truth must be non-empty CV_8UC1 images of one size, got " +
                                 std::to_string(labels.rows) + " x " + std::to_string(labels.cols) + " type " +
                                 cv::typeToString(labels.type()) + " and " + std::to_string(truth.rows) + " x " +
                                 std::to_string(truth.cols) + " type " + cv::typeToString(truth.type()));
            requireLabelValues(labels, "labels");
            requireLabelValues(truth, "truth");
        }

        void scoreCell(int label, int truth, LabelScores &scores)
        {
            if (truth == kLabelUnlabelled)
            {
                scores.unscored_labelled += label != kLabelUnlabelled ? 1 : 0;
                return;
            }
            ++scores.scored_cells;
            const bool truly_traversable = truth == kLabelTraversable;
            ClassScore &truth_class = truly_traversable ? scores.traversable : scores.non_traversable;
            ++truth_class.truth;
            if (label == kLabelUnlabelled)
                return;
            ClassScore &label_class = label == kLabelTraversable ? scores.traversable : scores.non_traversable;
            ++label_class.labelled;
            label_class.correct += label == truth ? 1 : 0;
        }

        std::string describe(const char *name, const ClassScore &score)
        {
            std::ostringstream text;
            text << std::fixed << std::setprecision(3) << name << ": precision " << score.precision() << " ("
                 << score.labelled << " labelled, " << score.correct << " correct), recall " << score.recall() << " (of "
                 << score.truth << ")";
            return text.str();
        }

        bool contains(const std::vector<std::uint16_t> &ids, std::uint16_t id)
        {
            return std::find(ids.begin(), ids.end(), id) != ids.end();
        }

        struct CellVotes
        {
            int traversable = 0;
            int non_traversable = 0;
        };

        std::uint8_t truthOf(const CellVotes &votes, const PointTruthOptions &options)
        {
            const int mapped = votes.traversable + votes.non_traversable;
            if (mapped < options.min_points)
                return kLabelUnlabelled;
            if (votes.non_traversable > options.majority * mapped)
                return kLabelNonTraversable;
            if (votes.traversable > options.majority * mapped)
                return kLabelTraversable;
            return kLabelUnlabelled;
        }
    }  // namespace

    double ClassScore::precision() const
    {
        return labelled == 0 ? 1.0 : static_cast<double>(correct) / static_cast<double>(labelled);
    }

    double ClassScore::recall() const
    {
        return truth == 0 ? 1.0 : static_cast<double>(correct) / static_cast<double>(truth);
    }

    ClassScore &ClassScore::operator+=(const ClassScore &other)
    {
        labelled += other.labelled;
        correct += other.correct;
        truth += other.truth;
        return *this;
    }

    LabelScores &LabelScores::operator+=(const LabelScores &other)
    {
        traversable += other.traversable;
        non_traversable += other.non_traversable;
        scored_cells += other.scored_cells;
        unscored_labelled += other.unscored_labelled;
        return *this;
    }

    std::string LabelScores::summary() const
    {
        return describe("traversable", traversable) + "; " + describe("non-traversable", non_traversable) + "; " +
               std::to_string(scored_cells) + " scored cells, " + std::to_string(unscored_labelled) +
               " labelled cells without truth";
    }

    LabelScores scoreLabels(const cv::Mat &labels, const cv::Mat &truth)
    {
        requireComparable(labels, truth);
        LabelScores scores;
        for (int row = 0; row < labels.rows; ++row)
        {
            const auto *label = labels.ptr<std::uint8_t>(row);
            const auto *known = truth.ptr<std::uint8_t>(row);
            for (int col = 0; col < labels.cols; ++col)
                scoreCell(label[col], known[col], scores);
        }
        return scores;
    }

    std::string PointTruthOptions::validate() const
    {
        if (min_points < 1)
            return "min_points: must be >= 1, got " + std::to_string(min_points);
        if (!(majority >= 0.5 && majority < 1.0))
            return "majority: must lie in [0.5, 1), got " + std::to_string(majority);
        return "";
    }

    cv::Mat groundTruthFromPointLabels(const std::vector<Eigen::Vector3f> &points_vehicle,
                                       const std::vector<std::uint16_t> &class_ids, const drive::PointLabelSpec &mapping,
                                       const PointTruthOptions &options, const LabelGrid &grid)
    {
        throwIfInvalid(options, "point truth");
        if (points_vehicle.size() != class_ids.size())
            throw InputError("point truth: " + std::to_string(points_vehicle.size()) + " points but " +
                             std::to_string(class_ids.size()) + " class ids");
        std::vector<CellVotes> votes(static_cast<std::size_t>(grid.cells()) * grid.cells());
        for (std::size_t i = 0; i < points_vehicle.size(); ++i)
        {
            const Eigen::Vector3f &p = points_vehicle[i];
            const std::optional<BevCell> cell = p.allFinite() ? grid.cellOf(p.x(), p.y()) : std::nullopt;
            if (!cell)
                continue;
            CellVotes &vote = votes[static_cast<std::size_t>(cell->row) * grid.cells() + cell->col];
            vote.traversable += contains(mapping.traversable, class_ids[i]) ? 1 : 0;
            vote.non_traversable += contains(mapping.non_traversable, class_ids[i]) ? 1 : 0;
        }
        cv::Mat truth = grid.makeImage(kLabelUnlabelled);
        for (int row = 0; row < grid.cells(); ++row)
            for (int col = 0; col < grid.cells(); ++col)
                truth.at<std::uint8_t>(row, col) = truthOf(votes[static_cast<std::size_t>(row) * grid.cells() + col], options);
        return truth;
    }
}  // namespace trav::labels
