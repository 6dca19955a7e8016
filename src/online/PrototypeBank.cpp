#include "trav/online/PrototypeBank.h"

#include "trav/core/Error.h"
#include "trav/core/InputLimits.h"
#include "trav/io/AtomicFile.h"
#include "trav/learning/NetworkConfig.h"

#include "SimilarityKernel.h"
#include "../common/JsonFields.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace trav::online
{
    namespace
    {
        constexpr const char *kBankFormat = "trav-prototypes/1";

        /// Normalises `values` [dimension] in place; false when a value is not finite or the norm is zero.
        bool normaliseInPlace(float *values, int dimension)
        {
            double squared = 0.0;
            for (int i = 0; i < dimension; ++i)
            {
                if (!std::isfinite(values[i]))
                    return false;
                squared += static_cast<double>(values[i]) * values[i];
            }
            if (!(squared > 0.0))
                return false;
            const float inverse = static_cast<float>(1.0 / std::sqrt(squared));
            for (int i = 0; i < dimension; ++i)
                values[i] *= inverse;
            return true;
        }

        float dot(const float *a, const float *b, int dimension)
        {
            float sum = 0.0F;
            for (int i = 0; i < dimension; ++i)
                sum += a[i] * b[i];
            return sum;
        }

        at::Tensor rowsOnCpu(const at::Tensor &rows, int dimension, const std::string &what)
        {
            if (!rows.defined() || rows.dim() != 2 || rows.size(1) != dimension)
            {
                std::ostringstream shape;
                shape << (rows.defined() ? rows.sizes() : at::IntArrayRef{});
                throw InputError(what + ": expected a [N, " + std::to_string(dimension) + "] tensor, got " +
                                 shape.str());
            }
            return rows.to(at::kCPU, at::kFloat).contiguous();
        }
    }  // namespace

    const char *toString(PrototypeMode mode)
    {
        return mode == PrototypeMode::Fixed ? "fixed" : "adaptive";
    }

    PrototypeMode parsePrototypeMode(const std::string &text)
    {
        if (text == "adaptive")
            return PrototypeMode::Adaptive;
        if (text == "fixed")
            return PrototypeMode::Fixed;
        throw InputError("prototypes: unknown '" + text + "' (adaptive or fixed)");
    }

    std::string PrototypeBankOptions::validate() const
    {
        if (!(new_prototype_similarity > -1.0 && new_prototype_similarity <= 1.0))
            return "new_prototype_similarity: must be in (-1, 1] (got " + std::to_string(new_prototype_similarity) +
                   ")";
        if (!(momentum >= 0.0 && momentum < 1.0))
            return "momentum: must be in [0, 1) (got " + std::to_string(momentum) + ")";
        if (capacity < 1)
            return "capacity: must be >= 1 (got " + std::to_string(capacity) + ")";
        if (min_support < 1)
            return "min_support: must be >= 1 (got " + std::to_string(min_support) + ")";
        return {};
    }

    PrototypeBank::PrototypeBank(int dimension, const PrototypeBankOptions &options)
        : dimension_(dimension), options_(options)
    {
        throwIfInvalid(options, "prototype bank");
        if (dimension < 1)
            throw InputError("prototype bank: dimension must be >= 1 (got " + std::to_string(dimension) + ")");
    }

    PrototypeBank::PrototypeBank(const at::Tensor &prototypes, const PrototypeBankOptions &options)
        : PrototypeBank(prototypes,
                        std::vector<std::int64_t>(prototypes.defined() && prototypes.dim() == 2
                                                      ? static_cast<std::size_t>(prototypes.size(0))
                                                      : 0,
                                                  std::max<std::int64_t>(1, options.min_support)),
                        options)
    {
    }

    PrototypeBank::PrototypeBank(const at::Tensor &prototypes, const std::vector<std::int64_t> &counts,
                                 const PrototypeBankOptions &options)
        : PrototypeBank(prototypes.defined() && prototypes.dim() == 2 ? static_cast<int>(prototypes.size(1)) : 0,
                        options)
    {
        const at::Tensor rows = rowsOnCpu(prototypes, dimension_, "prototype bank: prototypes");
        if (rows.size(0) < 1 || rows.size(0) > options.capacity)
            throw InputError("prototype bank: " + std::to_string(rows.size(0)) + " prototypes, need 1 .. capacity (" +
                             std::to_string(options.capacity) + ")");
        if (counts.size() != static_cast<std::size_t>(rows.size(0)))
            throw InputError("prototype bank: " + std::to_string(counts.size()) + " counts for " +
                             std::to_string(rows.size(0)) + " prototypes");
        std::vector<float> row(static_cast<std::size_t>(dimension_));
        for (std::int64_t k = 0; k < rows.size(0); ++k)
        {
            const float *source = rows.data_ptr<float>() + k * dimension_;
            row.assign(source, source + dimension_);
            if (!normaliseInPlace(row.data(), dimension_))
                throw InputError("prototype bank: prototype " + std::to_string(k) + " is not finite or is zero");
            const std::int64_t count = counts[static_cast<std::size_t>(k)];
            if (count < 1)
                throw InputError("prototype bank: prototype " + std::to_string(k) + " has count " +
                                 std::to_string(count) + " (must be >= 1)");
            add(row.data(), count);
        }
    }

    void PrototypeBank::add(const float *unit_sample, std::int64_t count)
    {
        values_.insert(values_.end(), unit_sample, unit_sample + dimension_);
        counts_.push_back(count);
        stale_.push_back(true);
    }

    void PrototypeBank::mergeClosestPair()
    {
        const std::size_t k = size(), stride = static_cast<std::size_t>(options_.capacity);
        pair_similarity_.resize(stride * stride);
        for (std::size_t a = 0; a < k; ++a)
            if (stale_[a])
            {
                for (std::size_t b = 0; b < k; ++b)
                {
                    const float s = a == b ? 1.0F : dot(prototype(a), prototype(b), dimension_);
                    pair_similarity_[a * stride + b] = s;
                    pair_similarity_[b * stride + a] = s;
                }
            }
        std::fill(stale_.begin(), stale_.end(), false);
        std::size_t best_a = 0, best_b = 1;
        float best = -std::numeric_limits<float>::infinity();
        for (std::size_t a = 0; a < k; ++a)
            for (std::size_t b = a + 1; b < k; ++b)
                if (const float s = pair_similarity_[a * stride + b]; s > best)
                {
                    best = s;
                    best_a = a;
                    best_b = b;
                }
        const double weight_a = static_cast<double>(counts_[best_a]), weight_b = static_cast<double>(counts_[best_b]);
        float *merged = prototype(best_a);
        const float *other = prototype(best_b);
        for (int i = 0; i < dimension_; ++i)
            merged[i] = static_cast<float>((weight_a * merged[i] + weight_b * other[i]) / (weight_a + weight_b));
        if (!normaliseInPlace(merged, dimension_))  // opposite vectors of equal weight: keep the first
            std::copy(prototype(best_a), prototype(best_a) + dimension_, merged);
        counts_[best_a] += counts_[best_b];
        values_.erase(values_.begin() + static_cast<std::ptrdiff_t>(best_b * dimension_),
                      values_.begin() + static_cast<std::ptrdiff_t>((best_b + 1) * dimension_));
        counts_.erase(counts_.begin() + static_cast<std::ptrdiff_t>(best_b));
        // Close the gap of row and column best_b in the cache; the merged prototype's row is stale.
        for (std::size_t a = 0; a < k; ++a)
        {
            float *row = pair_similarity_.data() + a * stride;
            std::copy(row + best_b + 1, row + k, row + best_b);
        }
        std::copy(pair_similarity_.begin() + static_cast<std::ptrdiff_t>((best_b + 1) * stride),
                  pair_similarity_.begin() + static_cast<std::ptrdiff_t>(k * stride),
                  pair_similarity_.begin() + static_cast<std::ptrdiff_t>(best_b * stride));
        stale_.erase(stale_.begin() + static_cast<std::ptrdiff_t>(best_b));
        stale_[best_a] = true;
    }

    PrototypeUpdate PrototypeBank::observe(const at::Tensor &samples)
    {
        const at::Tensor rows = rowsOnCpu(samples, dimension_, "prototype bank: samples");
        PrototypeUpdate update;
        if (options_.mode == PrototypeMode::Fixed)
        {
            update.skipped = static_cast<std::size_t>(rows.size(0));
            return update;
        }
        const float alpha = static_cast<float>(options_.new_prototype_similarity);
        const float m = static_cast<float>(options_.momentum);
        std::vector<float> z(static_cast<std::size_t>(dimension_));
        for (std::int64_t n = 0; n < rows.size(0); ++n)
        {
            const float *source = rows.data_ptr<float>() + n * dimension_;
            z.assign(source, source + dimension_);
            if (!normaliseInPlace(z.data(), dimension_))
            {
                ++update.skipped;
                continue;
            }
            ++update.samples;
            std::size_t best_index = 0;
            float best = -std::numeric_limits<float>::infinity();
            for (std::size_t k = 0; k < size(); ++k)
                if (const float s = dot(z.data(), prototype(k), dimension_); s > best)
                {
                    best = s;
                    best_index = k;
                }
            if (empty() || best < alpha)
            {
                if (size() >= static_cast<std::size_t>(options_.capacity))
                {
                    if (options_.capacity == 1)
                    {
                        // Nothing to merge: a one-prototype queue follows the newest environment instead.
                        std::copy(z.begin(), z.end(), prototype(0));
                        counts_[0] = 1;
                        stale_[0] = true;
                        ++update.opened;
                        continue;
                    }
                    mergeClosestPair();
                    ++update.merged;
                }
                add(z.data(), 1);
                ++update.opened;
                continue;
            }
            float *v = prototype(best_index);
            for (int i = 0; i < dimension_; ++i)
                v[i] = m * v[i] + (1.0F - m) * z[i];
            normaliseInPlace(v, dimension_);  // m v + (1 - m) z with s >= alpha > -1 is never zero
            ++counts_[best_index];
            stale_[best_index] = true;
            ++update.updated;
        }
        return update;
    }

    bool PrototypeBank::isSupported(std::size_t index) const
    {
        return options_.mode == PrototypeMode::Fixed || counts_[index] >= options_.min_support;
    }

    std::size_t PrototypeBank::supportedCount() const
    {
        std::size_t supported = 0;
        for (std::size_t k = 0; k < size(); ++k)
            supported += isSupported(k) ? 1 : 0;
        return supported;
    }

    std::vector<float> PrototypeBank::supportedRows() const
    {
        std::vector<float> rows;
        rows.reserve(values_.size());
        for (std::size_t k = 0; k < size(); ++k)
            if (isSupported(k))
                rows.insert(rows.end(), prototype(k), prototype(k) + dimension_);
        return rows;
    }

    at::Tensor PrototypeBank::similarity(const at::Tensor &features) const
    {
        if (!features.defined() || features.dim() != 2 || features.size(1) != dimension_)
            throw InputError("prototype bank: similarity needs [N, " + std::to_string(dimension_) + "] features");
        const std::size_t supported = supportedCount();
        if (supported == 0)
            throw InputError(empty() ? "prototype bank: no prototype yet (nothing has been driven over)"
                                     : "prototype bank: no prototype has min_support (" +
                                           std::to_string(options_.min_support) + ") samples yet");
        // The rows are read in place unless some prototypes are still candidates.
        std::vector<float> without_candidates;
        if (supported != size())
            without_candidates = supportedRows();
        const float *rows = supported == size() ? values_.data() : without_candidates.data();
        const auto k = static_cast<std::int64_t>(supported);
        if (features.device().is_cpu() && detail::hasVectorSimilarityKernel())
            return similarityOnCpu(features, rows, static_cast<int>(k));
        return detail::similarityByMatrixProduct(
            features, at::from_blob(const_cast<float *>(rows), {k, dimension_}, at::kFloat).clone());
    }

    at::Tensor PrototypeBank::similarityOnCpu(const at::Tensor &features, const float *rows, int count) const
    {
        // The features stay where they are (a [D, H, W] network output viewed as [N, D] is read in place) and
        // the [N, K] products never exist (docs/BENCHMARKS.md: faster than the BLAS path for 90,000 x 16 x 100).
        const at::Tensor values = features.scalar_type() == at::kFloat ? features : features.to(at::kFloat);
        const detail::FeatureView view{values.data_ptr<float>(), values.size(0), dimension_, values.stride(0),
                                       values.stride(1)};
        at::Tensor best = at::empty({view.pixels}, values.options());
        float *out = best.data_ptr<float>();
        constexpr std::int64_t kPixelsPerTask = 4096;
        at::parallel_for(0, view.pixels, kPixelsPerTask, [&](std::int64_t first, std::int64_t last) {
            detail::maxCosineSimilarity(view, first, last, rows, count, out + first);
        });
        return features.scalar_type() == at::kFloat ? best : best.to(features.scalar_type());
    }

    at::Tensor PrototypeBank::prototypes() const
    {
        return at::from_blob(const_cast<float *>(values_.data()),
                             {static_cast<std::int64_t>(size()), static_cast<std::int64_t>(dimension_)}, at::kFloat)
            .clone();
    }

    void PrototypeBank::save(const std::string &path) const
    {
        nlohmann::json json;
        json["format"] = kBankFormat;
        json["dimension"] = dimension_;
        json["options"] = {{"mode", toString(options_.mode)},
                           {"new_prototype_similarity", options_.new_prototype_similarity},
                           {"momentum", options_.momentum},
                           {"capacity", options_.capacity},
                           {"min_support", options_.min_support}};
        json["counts"] = counts_;
        nlohmann::json rows = nlohmann::json::array();
        for (std::size_t k = 0; k < size(); ++k)
            rows.push_back(std::vector<float>(prototype(k), prototype(k) + dimension_));
        json["prototypes"] = rows;
        io::writeTextFileAtomically(path, json.dump() + "\n");
    }

    PrototypeBank PrototypeBank::load(const std::string &path)
    {
        return loadFile(path, nullptr);
    }

    PrototypeBank PrototypeBank::load(const std::string &path, const PrototypeBankOptions &options)
    {
        return loadFile(path, &options);
    }

    namespace
    {
        nlohmann::json parseBankFile(const std::string &path)
        {
            requireRegularFile(path, path + " (prototype bank)");
            std::ifstream file(path);
            if (!file)
                throw InputError(path + ": cannot open the prototype bank");
            try
            {
                nlohmann::json json = nlohmann::json::parse(file);
                if (!json.is_object() || json.value("format", "") != kBankFormat)
                    throw InputError(path + ": format: expected '" + std::string(kBankFormat) + "'");
                return json;
            }
            catch (const nlohmann::json::exception &e)
            {
                throw InputError(path + ": not a prototype bank (" + e.what() + ")");
            }
        }
    }  // namespace

    PrototypeBank PrototypeBank::loadFile(const std::string &path, const PrototypeBankOptions *override_options)
    {
        const nlohmann::json json = parseBankFile(path);
        try
        {
            namespace field = json_fields;
            const int dimension = field::integer<int>(json.at("dimension"), path, "dimension", 1,
                                                             learning::kMaxFeatureDim);
            PrototypeBankOptions options;
            if (override_options)
                options = *override_options;
            else
            {
                const nlohmann::json &stored = json.at("options");
                options.mode = parsePrototypeMode(stored.at("mode").get<std::string>());
                options.new_prototype_similarity =
                    field::real(stored.at("new_prototype_similarity"), path, "options.new_prototype_similarity");
                options.momentum = field::real(stored.at("momentum"), path, "options.momentum");
                options.capacity = field::integer<int>(stored.at("capacity"), path, "options.capacity");
                if (stored.contains("min_support"))  // older banks: none
                    options.min_support =
                        field::integer<std::int64_t>(stored.at("min_support"), path, "options.min_support");
                if (const std::string problem = options.validate(); !problem.empty())
                    throw InputError(path + ": options." + problem);
            }
            const auto &rows = json.at("prototypes");
            const auto &counts = json.at("counts");
            if (!rows.is_array() || !counts.is_array() || rows.size() != counts.size())
                throw InputError(path + ": prototypes / counts: different lengths");
            if (rows.empty())
                return PrototypeBank(dimension, options);
            std::vector<float> values;
            std::vector<std::int64_t> stored_counts;
            for (std::size_t k = 0; k < rows.size(); ++k)
            {
                const std::string row_field = "prototypes[" + std::to_string(k) + "]";
                if (!rows[k].is_array() || rows[k].size() != static_cast<std::size_t>(dimension))
                    throw InputError(path + ": " + row_field + ": " +
                                     (rows[k].is_array() ? std::to_string(rows[k].size()) + " values" : "not an array") +
                                     ", dimension is " + std::to_string(dimension));
                for (std::size_t d = 0; d < rows[k].size(); ++d)
                    values.push_back(field::single(rows[k][d], path, row_field + "[" + std::to_string(d) + "]"));
                // A stored count below 1 (an older writer's) still counts the prototype once.
                stored_counts.push_back(std::max<std::int64_t>(
                    1, field::integer<std::int64_t>(counts[k], path, "counts[" + std::to_string(k) + "]")));
            }
            const at::Tensor tensor =
                at::from_blob(values.data(), {static_cast<std::int64_t>(rows.size()), dimension}, at::kFloat).clone();
            return PrototypeBank(tensor, stored_counts, options);
        }
        catch (const nlohmann::json::exception &e)
        {
            throw InputError(path + ": malformed prototype bank (" + e.what() + ")");
        }
    }
}  // namespace trav::online
