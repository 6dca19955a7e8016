#include "trav/online/SimilarityMapping.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"
#include "trav/io/AtomicFile.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace trav::online
{
    namespace
    {
        constexpr const char *kMappingFormat = "trav-similarity-mapping/1";
        constexpr double kMinWidth = 1e-4;
        constexpr double kMaxWidth = 10.0;

        std::vector<double> finiteValues(const std::vector<float> &values)
        {
            std::vector<double> finite;
            finite.reserve(values.size());
            for (const float v : values)
                if (std::isfinite(v))
                    finite.push_back(v);
            return finite;
        }

        double mean(const std::vector<double> &values)
        {
            double sum = 0.0;
            for (const double v : values)
                sum += v;
            return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
        }

        double logistic(double z)
        {
            return z >= 0.0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
        }
    }  // namespace

    const char *toString(SimilarityMapping::Kind kind)
    {
        return kind == SimilarityMapping::Kind::Logistic ? "logistic" : "linear";
    }

    std::string SimilarityMapping::validate() const
    {
        if (kind == Kind::Linear)
        {
            if (!(zero_at >= -1.0 && zero_at < one_at && one_at <= 1.0))
                return "mapping: need -1 <= zero_at < one_at <= 1 (got zero_at " + std::to_string(zero_at) +
                       ", one_at " + std::to_string(one_at) + ")";
            return {};
        }
        if (!(centre >= -1.0 && centre <= 1.0))
            return "mapping.centre: must be in [-1, 1] (got " + std::to_string(centre) + ")";
        if (!(width >= kMinWidth && width <= kMaxWidth))
            return "mapping.width: must be in [1e-4, 10] (got " + std::to_string(width) + ")";
        return {};
    }

    float SimilarityMapping::operator()(float similarity) const
    {
        if (kind == Kind::Logistic)
            return static_cast<float>(logistic((similarity - centre) / width));
        const double t = (similarity - zero_at) / (one_at - zero_at);
        return static_cast<float>(std::clamp(t, 0.0, 1.0));
    }

    SimilarityMappingFit fitLogisticMapping(const std::vector<float> &traversable,
                                            const std::vector<float> &non_traversable)
    {
        const std::vector<double> positive = finiteValues(traversable);
        const std::vector<double> negative = finiteValues(non_traversable);
        if (positive.empty() || negative.empty())
            throw InputError("similarity mapping: need finite similarities of both classes (got " +
                             std::to_string(positive.size()) + " traversable, " + std::to_string(negative.size()) +
                             " non-traversable)");
        const double mean_positive = mean(positive), mean_negative = mean(negative);
        if (!(mean_positive > mean_negative))
            throw InputError("similarity mapping: the traversable labels are not more similar to the prototypes "
                             "than the non-traversable ones (means " + std::to_string(mean_positive) + " and " +
                             std::to_string(mean_negative) + "): no increasing mapping separates them");

        // Maximise sum_i w_i log p(y_i | s_i), p = logistic(a s + b), each class weighing 1/2 in total, minus a
        // ridge on a (separable data would send a to infinity). Newton's method on (a, b) from the midpoint.
        const double weight_positive = 0.5 / static_cast<double>(positive.size());
        const double weight_negative = 0.5 / static_cast<double>(negative.size());
        constexpr double kRidge = 1e-9;
        double a = 1.0 / 0.05, b = -a * 0.5 * (mean_positive + mean_negative);
        for (int iteration = 0; iteration < 100; ++iteration)
        {
            double g_a = -kRidge * a, g_b = 0.0, h_aa = kRidge, h_ab = 0.0, h_bb = 0.0;
            const auto accumulate = [&](const std::vector<double> &values, double label, double weight) {
                for (const double s : values)
                {
                    const double p = logistic(a * s + b);
                    const double residual = weight * (label - p);
                    const double curvature = weight * p * (1.0 - p);
                    g_a += residual * s;
                    g_b += residual;
                    h_aa += curvature * s * s;
                    h_ab += curvature * s;
                    h_bb += curvature;
                }
            };
            accumulate(positive, 1.0, weight_positive);
            accumulate(negative, 0.0, weight_negative);
            const double determinant = h_aa * h_bb - h_ab * h_ab;
            if (!(determinant > 0.0))
                break;
            const double step_a = (h_bb * g_a - h_ab * g_b) / determinant;
            const double step_b = (h_aa * g_b - h_ab * g_a) / determinant;
            a += step_a;
            b += step_b;
            a = std::clamp(a, 1.0 / kMaxWidth, 1.0 / kMinWidth);
            if (std::abs(step_a) < 1e-9 * std::max(1.0, std::abs(a)) && std::abs(step_b) < 1e-9 * std::max(1.0, std::abs(b)))
                break;
        }

        SimilarityMappingFit fit;
        fit.mapping.kind = SimilarityMapping::Kind::Logistic;
        fit.mapping.width = std::clamp(1.0 / a, kMinWidth, kMaxWidth);
        fit.mapping.centre = std::clamp(-b / a, -1.0, 1.0);
        fit.traversable = positive.size();
        fit.non_traversable = negative.size();
        double t_positive = 0.0, t_negative = 0.0;
        for (const double s : positive)
            t_positive += fit.mapping(static_cast<float>(s));
        for (const double s : negative)
            t_negative += fit.mapping(static_cast<float>(s));
        fit.mean_traversable = t_positive / static_cast<double>(positive.size());
        fit.mean_non_traversable = t_negative / static_cast<double>(negative.size());
        return fit;
    }

    void saveSimilarityMapping(const SimilarityMappingFit &fit, const std::string &path)
    {
        throwIfInvalid(fit.mapping, "similarity mapping");
        nlohmann::ordered_json json;
        json["format"] = kMappingFormat;
        json["kind"] = toString(fit.mapping.kind);
        if (fit.mapping.kind == SimilarityMapping::Kind::Logistic)
        {
            json["centre"] = fit.mapping.centre;
            json["width"] = fit.mapping.width;
        }
        else
        {
            json["zero_at"] = fit.mapping.zero_at;
            json["one_at"] = fit.mapping.one_at;
        }
        json["fitted_on"] = {{"labels", "self-supervised labels of the training frames"},
                             {"traversable", fit.traversable},
                             {"non_traversable", fit.non_traversable},
                             {"mean_t_traversable", fit.mean_traversable},
                             {"mean_t_non_traversable", fit.mean_non_traversable}};
        const std::string text = json.dump(2) + "\n";
        io::writeFileAtomically(path, [&](const std::string &temp) {
            std::ofstream out(temp, std::ios::binary);
            out << text;
            if (!out.flush())
                throw InputError(path + ": cannot write the similarity mapping");
        });
    }

    SimilarityMapping loadSimilarityMapping(const std::string &path)
    {
        requireRegularFile(path, path + " (similarity mapping)");
        std::ifstream file(path);
        if (!file)
            throw InputError(path + ": cannot open the similarity mapping");
        SimilarityMapping mapping;
        try
        {
            const nlohmann::json json = nlohmann::json::parse(file);
            if (!json.is_object() || json.value("format", "") != kMappingFormat)
                throw InputError(path + ": format: expected '" + std::string(kMappingFormat) + "'");
            const std::string kind = json.at("kind").get<std::string>();
            if (kind == "logistic")
            {
                mapping.kind = SimilarityMapping::Kind::Logistic;
                mapping.centre = json.at("centre").get<double>();
                mapping.width = json.at("width").get<double>();
            }
            else if (kind == "linear")
            {
                mapping.zero_at = json.at("zero_at").get<double>();
                mapping.one_at = json.at("one_at").get<double>();
            }
            else
                throw InputError(path + ": kind: unknown '" + kind + "' (linear or logistic)");
        }
        catch (const nlohmann::json::exception &e)
        {
            throw InputError(path + ": malformed similarity mapping (" + e.what() + ")");
        }
        if (const std::string problem = mapping.validate(); !problem.empty())
            throw InputError(path + ": " + problem);
        return mapping;
    }
}  // namespace trav::online
