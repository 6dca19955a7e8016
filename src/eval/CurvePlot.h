#pragma once
/// \file
/// \brief Internal: drawing the ROC and PR panels of curves.png.

#include "trav/eval/BinaryMetrics.h"

#include <opencv2/core.hpp>

#include <string>

namespace trav::eval::detail
{
    /// \brief ROC (left: FPR vs TPR, chance diagonal) and PR (right: recall vs precision, step-wise as AP
    /// integrates it, chance line at the positive rate), tau* marked on both, AUROC / AP in the legends.
    cv::Mat drawCurvePanels(const BinaryMetrics &metrics, const std::string &title);
}  // namespace trav::eval::detail
