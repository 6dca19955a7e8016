#include "trav/eval/EvaluationReport.h"

#include "CurvePlot.h"
#include "EvalFiles.h"

#include "trav/core/Error.h"
#include "trav/eval/Reliability.h"
#include "trav/io/AtomicFile.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <sstream>

namespace trav::eval
{
    namespace
    {
        namespace fs = std::filesystem;

        /// NaN and infinities become null (nlohmann's dump() does that too; explicit here for clarity).
        nlohmann::ordered_json number(double value)
        {
            return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
        }

        std::string csvNumber(double value)
        {
            if (std::isnan(value))
                return "nan";
            if (std::isinf(value))
                return value > 0 ? "inf" : "-inf";
            std::ostringstream text;
            text << std::setprecision(12) << value;
            return text.str();
        }

        nlohmann::ordered_json calibrationJson(const Reliability &reliability)
        {
            nlohmann::ordered_json bins = nlohmann::ordered_json::array();
            for (const ReliabilityBin &bin : reliability.bins)
                bins.push_back({{"lower", bin.lower},
                                {"upper", bin.upper},
                                {"cells", bin.samples},
                                {"mean_score", number(bin.mean_score)},
                                {"traversable_fraction", number(bin.traversable_fraction)}});
            return {{"ece", number(reliability.expected_calibration_error)},
                    {"mce", number(reliability.max_calibration_error)},
                    {"bins", bins}};
        }
    }  // namespace

    std::string metricsJson(const DriveEvaluation &evaluation)
    {
        const BinaryMetrics &m = evaluation.metrics;
        const OperatingPoint &best = m.best_f1;
        nlohmann::ordered_json notes = nlohmann::ordered_json::array();
        for (const std::string &note : m.notes())
            notes.push_back(note);
        if (evaluation.frames_missing > 0)
            notes.push_back(std::to_string(evaluation.frames_missing) +
                            " frame(s) with ground truth have no prediction: their cells count as not covered");
        nlohmann::ordered_json json = {
            {"format", "trav-eval/1"},
            {"drive", evaluation.drive_folder},
            {"drive_name", evaluation.drive_name},
            {"prediction", evaluation.prediction_folder},
            {"method", evaluation.method},
            {"run_drive", evaluation.run_drive},
            {"positive_class", "traversable (gt 255); score p = prediction code / 254"},
            {"threshold_rule", "predicted traversable when p >= tau"},
            {"auroc", number(m.auroc)},
            {"ap", number(m.average_precision)},
            {"tau_star", number(best.threshold)},
            {"f1", number(best.f1)},
            {"precision", number(best.precision)},
            {"recall", number(best.recall)},
            {"fpr", number(best.fpr)},
            {"fnr", number(best.fnr)},
            {"coverage", number(evaluation.coverage)},
            {"cells",
             {{"labelled", evaluation.labelled_cells},
              {"scored", evaluation.scored_cells},
              {"positives", m.positives},
              {"negatives", m.negatives},
              {"tp", best.true_positives},
              {"fp", best.false_positives},
              {"tn", best.true_negatives},
              {"fn", best.false_negatives}}},
            {"frames",
             {{"in_drive", evaluation.frames_in_drive},
              {"scored", evaluation.frames_scored},
              {"missing_prediction", evaluation.frames_missing},
              {"without_gt", evaluation.frames_without_gt}}},
            {"calibration", calibrationJson(reliabilityOf(evaluation.histogram))},
            {"notes", notes},
        };
        return json.dump(2) + "\n";
    }

    std::string curvesCsv(const BinaryMetrics &metrics)
    {
        std::ostringstream csv;
        csv << "curve,threshold,x,y\n";
        for (const RocPoint &point : metrics.roc)
            csv << "roc," << csvNumber(point.threshold) << ',' << csvNumber(point.fpr) << ',' << csvNumber(point.tpr)
                << '\n';
        for (const PrPoint &point : metrics.pr)
            csv << "pr," << csvNumber(point.threshold) << ',' << csvNumber(point.recall) << ','
                << csvNumber(point.precision) << '\n';
        return csv.str();
    }

    cv::Mat drawCurves(const BinaryMetrics &metrics, const std::string &title)
    {
        return detail::drawCurvePanels(metrics, title);
    }

    void writeEvaluation(const DriveEvaluation &evaluation, const std::string &out_folder)
    {
        std::error_code error;
        fs::create_directories(out_folder, error);
        if (error || !fs::is_directory(out_folder))
            throw InputError("output folder '" + out_folder + "': cannot be created" +
                             (error ? ": " + error.message() : std::string()));
        std::string title = evaluation.method.empty() ? std::string("prediction") : evaluation.method;
        title += " on " + (evaluation.drive_name.empty() ? evaluation.drive_folder : evaluation.drive_name);
        const cv::Mat picture = drawCurves(evaluation.metrics, title);
        const cv::Mat reliability = drawReliability(reliabilityOf(evaluation.histogram), title);
        const std::string reliability_png = (fs::path(out_folder) / "reliability.png").string();
        const std::string png = (fs::path(out_folder) / "curves.png").string();
        const std::string csv_path = (fs::path(out_folder) / "curves.csv").string();
        const std::string json_path = (fs::path(out_folder) / "metrics.json").string();
        const std::string csv = curvesCsv(evaluation.metrics);
        const std::string json = metricsJson(evaluation);
        io::writeFilesAtomically({
            {png, [&](const std::string &temp) { detail::writePng(temp, png, picture); }},
            {reliability_png, [&](const std::string &temp) { detail::writePng(temp, reliability_png, reliability); }},
            {csv_path,
             [&](const std::string &temp) {
                 std::ofstream out(temp, std::ios::binary | std::ios::trunc);
                 out << csv;
                 out.close();
                 if (!out)
                     throw InputError("cannot write '" + csv_path + "'");
             }},
            {json_path,
             [&](const std::string &temp) {
                 std::ofstream out(temp, std::ios::binary | std::ios::trunc);
                 out << json;
                 out.close();
                 if (!out)
                     throw InputError("cannot write '" + json_path + "'");
             }},
        });
    }
}  // namespace trav::eval
