#pragma once
/// \file
/// \brief Writing an evaluation: `metrics.json` (every number, the calibration too), `curves.csv` (ROC and
/// PR points for machines), `curves.png` (ROC and PR side by side for people) and `reliability.png` (the
/// reliability diagram, Reliability.h).

#include "trav/eval/DriveEvaluation.h"

#include <opencv2/core.hpp>

#include <string>

namespace trav::eval
{
    /// \brief The content of `metrics.json` (format `trav-eval/1`); undefined values are null.
    std::string metricsJson(const DriveEvaluation &evaluation);

    /// \brief The content of `curves.csv`: header `curve,threshold,x,y`; rows `roc,<tau>,<fpr>,<tpr>`
    /// then `pr,<tau>,<recall>,<precision>`, decreasing threshold, the first of each at threshold `inf`.
    std::string curvesCsv(const BinaryMetrics &metrics);

    /// \brief The ROC (left) and PR (right) curves with axes, chance lines, AUROC / AP in the legends.
    /// \param title shown above the plots (e.g. method and drive)
    cv::Mat drawCurves(const BinaryMetrics &metrics, const std::string &title);

    /// \brief Creates `out_folder` if needed and writes `metrics.json`, `curves.csv`, `curves.png` and
    /// `reliability.png` into
    /// it, each atomically (metrics.json last). \throws InputError naming the path that cannot be written.
    void writeEvaluation(const DriveEvaluation &evaluation, const std::string &out_folder);
}  // namespace trav::eval
