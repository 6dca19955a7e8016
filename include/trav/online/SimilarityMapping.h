#pragma once
/// \file
/// \brief The documented, monotone rule from a pixel's cosine similarity to the prototype queue (section III-D)
/// to traversability T in [0, 1], and its fit on a model's self-supervised training labels.
///
/// The paper says only that T is "the similarity ... with a range of [0, 1]". The default, Linear over the cosine's
/// whole range, T = (s + 1) / 2, keeps the order of every similarity. Clamping the cosine at 0 (the default until
/// 2026-12-21) tied every cell whose feature points away from all prototypes at T = 0: with the one prototype an
/// adaptive queue opens on a drive of one surface, 46 % of the observed cells of an unseen drive, and AUROC 0.843
/// against 0.903 with the whole range (docs/BENCHMARKS.md, "Dense BEVs, night, and the similarity's whole range"). Logistic, T = 1 / (1 + exp(-(s - centre) / width)),
/// with centre and width fitted by class-balanced logistic regression on the similarities of the training
/// frames' traversable and non-traversable (self-supervised) labels, never on ground truth, is the opt-in
/// alternative. Measured on the demo model it did worse (AUROC 0.849 -> 0.797): wheel tracks and sure obstacles
/// are separated by a wide gap, so the fit is steep and centred below most of the terrain, which then ties at
/// T = 1. A mapping that separates needs labels of the hard cases (docs/BENCHMARKS.md, "Similarity mapping").

#include <string>
#include <vector>

namespace trav::online
{
    /// \brief s in [-1, 1] -> T in [0, 1], non-decreasing in s.
    struct SimilarityMapping
    {
        enum class Kind
        {
            Linear,   ///< T = clamp((s - zero_at) / (one_at - zero_at), 0, 1)
            Logistic  ///< T = 1 / (1 + exp(-(s - centre) / width))
        };
        Kind kind = Kind::Linear;
        /// \brief Linear: the similarity mapped to T = 0, in [-1, one_at). The defaults (-1, 1) read "opposite to
        /// everything driven on" as 0, "orthogonal" as 1/2 and "equal to a prototype" as 1.
        double zero_at = -1.0;
        double one_at = 1.0;  ///< Linear: the similarity mapped to T = 1, in (zero_at, 1]
        double centre = 0.5;  ///< Logistic: the similarity at T = 1/2, in [-1, 1]
        double width = 0.05;  ///< Logistic: similarity per unit of log-odds, in [1e-4, 10]

        /// \brief Empty when valid, else what is wrong, naming the field ("mapping.width: ...").
        std::string validate() const;
        /// \brief T of `similarity`; NaN stays NaN (a feature with a non-finite value).
        float operator()(float similarity) const;
    };

    /// \brief "linear" / "logistic".
    const char *toString(SimilarityMapping::Kind kind);

    /// \brief What the fit saw.
    struct SimilarityMappingFit
    {
        SimilarityMapping mapping;     ///< Logistic
        std::size_t traversable = 0;   ///< similarities of traversable-labelled pixels used
        std::size_t non_traversable = 0;
        /// \brief Mean T of each class under the fitted mapping (a separation summary, not a calibration claim:
        /// the self-supervised labels hold no hard negatives).
        double mean_traversable = 0.0;
        double mean_non_traversable = 0.0;
    };

    /// \brief Class-balanced logistic regression of "traversable" on the similarity (Newton's method; each class
    /// weighs one half whatever its count, a tiny ridge keeps separable data finite; width is clamped to its
    /// valid range). \throws InputError when a class has no finite value or when the traversable similarities
    /// are not higher than the non-traversable ones (no increasing mapping separates them).
    SimilarityMappingFit fitLogisticMapping(const std::vector<float> &traversable,
                                            const std::vector<float> &non_traversable);

    /// \brief Writes `format: trav-similarity-mapping/1` JSON (kind and its fields, plus the fit's counts and
    /// means when given), atomically. \throws InputError naming the path when it cannot be written.
    void saveSimilarityMapping(const SimilarityMappingFit &fit, const std::string &path);
    /// \brief Reads what saveSimilarityMapping() wrote. \throws InputError naming the file and field.
    SimilarityMapping loadSimilarityMapping(const std::string &path);

    /// \brief The file a model folder keeps its fitted mapping in (written by `trav train`).
    constexpr const char *kSimilarityMappingFile = "similarity_mapping.json";
}  // namespace trav::online
