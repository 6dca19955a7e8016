#pragma once
/// \file
/// \brief How good self-supervised labels are: precision and recall of label images against ground truth,
/// per label class, and ground truth made from per-point class labels (RELLIS-3D).

#include "trav/drive/DriveSpec.h"
#include "trav/labels/LabelGrid.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace trav::labels
{
    /// \brief Counts of one label class (traversable or non-traversable) over the scored cells, i.e. the
    /// cells whose truth is known (0 or 255; 128 is not scored).
    struct ClassScore
    {
        std::size_t labelled = 0;  ///< scored cells given this label
        std::size_t correct = 0;   ///< of those, the truth is this class
        std::size_t truth = 0;     ///< scored cells whose truth is this class

        /// \brief correct / labelled; 1 when nothing was labelled (no label was wrong): check `labelled`
        /// before reading much into it.
        double precision() const;
        /// \brief correct / truth; 1 when the truth has no such cell (none was missed).
        double recall() const;

        ClassScore &operator+=(const ClassScore &other);
    };

    /// \brief Precision and recall of both label classes.
    struct LabelScores
    {
        ClassScore traversable;
        ClassScore non_traversable;
        std::size_t scored_cells = 0;        ///< cells with truth 0 or 255
        std::size_t unscored_labelled = 0;   ///< labelled cells whose truth is unknown (128)

        LabelScores &operator+=(const LabelScores &other);
        /// \brief One line, e.g. "traversable: precision 0.995 (1234 labelled), recall 0.120; ...".
        std::string summary() const;
    };

    /// \brief Scores `labels` (255 traversable, 0 non-traversable, 128 unlabelled) against `truth` (gt/:
    /// 255 / 0 / 128). Cells whose truth is 128 are not scored; unlabelled cells count only in recall.
    /// \throws InputError when the images are not CV_8UC1 of the same size, or hold values other than
    /// 0 / 128 / 255 (naming the image and the first bad cell).
    LabelScores scoreLabels(const cv::Mat &labels, const cv::Mat &truth);

    /// \brief The rule that turns per-point class labels into per-cell truth.
    struct PointTruthOptions
    {
        /// \brief A cell needs at least this many points of mapped classes (traversable or non-traversable
        /// ids) to be scored, >= 1. Points of other classes (void, sky, water, ...) are ignored.
        int min_points = 3;
        /// \brief A cell is truly non-traversable when more than this fraction of its mapped points are of
        /// non-traversable classes, truly traversable when more than this fraction are traversable, and
        /// unknown otherwise; in [0.5, 1).
        double majority = 0.5;

        /// \brief Empty when valid, else what is wrong, naming the option.
        std::string validate() const;
    };

    /// \brief Ground truth in the grid from labelled points: each point (vehicle frame) falls into the cell
    /// of its (x, y); the cell's truth follows PointTruthOptions with the class mapping of drive.yaml's
    /// point_labels (the paper's: dirt, grass, asphalt, concrete, mud traversable; tree, pole, vehicle,
    /// object, person, fence, barrier, rubble, bush not).
    /// \param class_ids one class id per point (drive::classIdOf() of the SemanticKITTI label)
    /// \return grid-sized CV_8UC1 of 255 / 0 / 128. Non-finite points are skipped.
    /// \throws InputError when the sizes differ or the options are invalid.
    cv::Mat groundTruthFromPointLabels(const std::vector<Eigen::Vector3f> &points_vehicle,
                                       const std::vector<std::uint16_t> &class_ids,
                                       const drive::PointLabelSpec &mapping, const PointTruthOptions &options = {},
                                       const LabelGrid &grid = LabelGrid());
}  // namespace trav::labels
