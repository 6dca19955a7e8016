#pragma once
/// \file
/// \brief The online prototype queue V_trav of the method paper (section III-D): features sampled under the
/// wheels while driving are clustered by a Chinese-restaurant process, and traversability is the
/// similarity of a pixel's feature to the queue.

#include <ATen/core/Tensor.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace trav::online
{
    /// \brief Whether the bank learns while driving.
    enum class PrototypeMode
    {
        Adaptive,  ///< the CRP update below, every frame
        Fixed      ///< prototypes given once (e.g. from the training set) and never changed (the ablation)
    };
    /// \brief "adaptive" / "fixed".
    const char *toString(PrototypeMode mode);
    /// \brief \throws InputError "prototypes: unknown 'x' (adaptive or fixed)".
    PrototypeMode parsePrototypeMode(const std::string &text);

    /// \brief Settings of a PrototypeBank (the paper's values by default).
    struct PrototypeBankOptions
    {
        PrototypeMode mode = PrototypeMode::Adaptive;
        /// \brief alpha: a sample whose best cosine similarity to the queue is below this opens a new
        /// prototype, in (-1, 1].
        double new_prototype_similarity = 0.9;
        /// \brief m in `v_new = m v_max + (1 - m) z` (section III-D), in [0, 1).
        double momentum = 0.99;
        /// \brief The most prototypes the queue holds, >= 1. When a new one would exceed it, the two most
        /// similar prototypes are merged first (their count-weighted mean, renormalised): the queue keeps
        /// the variety of the terrain seen rather than only the latest (see PrototypeBank::observe).
        int capacity = 100;
        /// \brief Samples a prototype must have absorbed before it counts in similarity() [samples], >= 1
        /// (1 = the paper's CRP, where one wheel sample opens a prototype that speaks at once). Until then it is
        /// a candidate: it gathers samples like any prototype but changes no T, so a few odd wheel cells (a
        /// bump, a mislabelled edge) cannot open a prototype that turns the terrain like them green. 50 is
        /// about a third of the wheel samples of one frame at 10 Hz; chosen on validation drives
        /// (docs/BENCHMARKS.md, "Prototypes need support"). Adaptive mode only: a fixed bank's prototypes were
        /// chosen offline and all count.
        std::int64_t min_support = 50;
        /// \brief Empty when valid, else what is wrong, naming the option.
        std::string validate() const;
    };

    /// \brief What one observe() call did.
    struct PrototypeUpdate
    {
        std::size_t samples = 0;   ///< finite, non-zero samples used
        std::size_t opened = 0;    ///< new prototypes
        std::size_t updated = 0;   ///< momentum updates of an existing prototype
        std::size_t merged = 0;    ///< merges made to stay within capacity
        std::size_t skipped = 0;   ///< samples with a non-finite value or zero norm, ignored
    };

    /// \brief The queue of unit prototype vectors (D-dimensional, on the CPU) and the rules that grow it.
    ///
    /// Every sample z (L2-normalised first) is handled in order: with an empty queue it becomes the first
    /// prototype; else s = max_i cos(z, v_i); s < alpha opens a new prototype z (merging the closest pair
    /// first when the queue is full); otherwise the best v becomes normalise(m v + (1 - m) z). In Fixed mode
    /// observe() changes nothing. Prototypes stay unit vectors, so cosine similarity is a dot product.
    class PrototypeBank
    {
    public:
        /// \throws InputError for invalid options or dimension < 1.
        PrototypeBank(int dimension, const PrototypeBankOptions &options = {});
        /// \brief A bank holding `prototypes` [K, D] (rows normalised), e.g. K-means centres of the training
        /// set's traversable features for Fixed mode; each starts with `min_support` samples, so all count at
        /// once. \throws InputError when the tensor is not 2-D with 1 <= K <= capacity finite non-zero rows.
        PrototypeBank(const at::Tensor &prototypes, const PrototypeBankOptions &options);
        /// \brief As above, with the samples each prototype stands for (e.g. its K-means cluster's size; a
        /// saved bank's counts). \throws InputError also when `counts` has not K values >= 1.
        PrototypeBank(const at::Tensor &prototypes, const std::vector<std::int64_t> &counts,
                      const PrototypeBankOptions &options);

        /// \brief The CRP update with `samples` [N, D] (any device and float type), in row order.
        /// \throws InputError when the samples are not [N, D].
        PrototypeUpdate observe(const at::Tensor &samples);

        /// \brief max_i cos(f, v_i) over the supported prototypes (see PrototypeBankOptions::min_support) for
        /// every row of `features` [N, D] (normalised here), on the features' device: [N] in [-1, 1]; NaN for a
        /// feature with a non-finite value, 0 for a zero one. Any strides: on the CPU a network's [D, H, W]
        /// output is read in place through `map.reshape({D, -1}).t()`.
        /// \throws InputError for a wrong shape or a bank without a supported prototype.
        at::Tensor similarity(const at::Tensor &features) const;

        /// \brief [K, D] float32 on the CPU, unit rows.
        at::Tensor prototypes() const;
        std::size_t size() const
        {
            return counts_.size();
        }
        bool empty() const
        {
            return counts_.empty();
        }
        /// \brief Prototypes that count in similarity(): all of a fixed bank, else those with at least
        /// `min_support` samples.
        std::size_t supportedCount() const;
        /// \brief Whether similarity() has anything to compare with (else the bank knows nothing yet).
        bool hasSupportedPrototype() const
        {
            return supportedCount() > 0;
        }
        int dimension() const
        {
            return dimension_;
        }
        /// \brief Samples each prototype has absorbed (a new one starts at 1; a merge adds the counts).
        const std::vector<std::int64_t> &counts() const
        {
            return counts_;
        }
        const PrototypeBankOptions &options() const
        {
            return options_;
        }

        /// \brief Writes the bank as JSON (`format: trav-prototypes/1`, dimension, options, counts,
        /// prototypes), atomically. \throws InputError naming the path when it cannot be written.
        void save(const std::string &path) const;
        /// \brief Reads what save() wrote; `options` replace the stored ones when given (e.g. to continue an
        /// earlier drive's bank in Fixed mode). \throws InputError naming the file and field.
        static PrototypeBank load(const std::string &path);
        static PrototypeBank load(const std::string &path, const PrototypeBankOptions &options);

    private:
        float *prototype(std::size_t index)
        {
            return values_.data() + index * static_cast<std::size_t>(dimension_);
        }
        const float *prototype(std::size_t index) const
        {
            return values_.data() + index * static_cast<std::size_t>(dimension_);
        }
        bool isSupported(std::size_t index) const;
        /// \brief The supported prototypes' rows, K' x D row-major (similarity() copies them only when some
        /// prototypes are candidates).
        std::vector<float> supportedRows() const;
        /// \brief similarity() on the CPU against `count` unit rows (count x D, row-major).
        at::Tensor similarityOnCpu(const at::Tensor &features, const float *rows, int count) const;
        static PrototypeBank loadFile(const std::string &path, const PrototypeBankOptions *override_options);
        void add(const float *unit_sample, std::int64_t count);
        void mergeClosestPair();

        int dimension_;
        PrototypeBankOptions options_;
        std::vector<float> values_;        ///< K x D, row-major, unit rows
        std::vector<std::int64_t> counts_;  ///< K
        /// \brief Cache for mergeClosestPair(): cosine similarity of prototype pairs (capacity x capacity,
        /// row-major), valid for rows whose `stale_` flag is clear; momentum updates only mark rows stale,
        /// so a merge costs O(K^2 + stale K D) instead of O(K^2 D).
        std::vector<float> pair_similarity_;
        std::vector<bool> stale_;
    };
}  // namespace trav::online
