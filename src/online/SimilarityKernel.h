#pragma once
/// \file
/// \brief Private to trav::online: the two implementations behind PrototypeBank::similarity, the max over unit
/// prototypes of a pixel feature's cosine similarity: a CPU kernel for any memory layout of the features, and a
/// matrix product for other devices.

#include <ATen/core/Tensor.h>

#include <cstdint>

namespace trav::online::detail
{
    /// \brief Where a [pixels, dimension] float matrix lies in memory: element (n, d) is at
    /// `data[n * pixel_stride + d * channel_stride]`. A network's [D, H, W] output is pixel_stride 1,
    /// channel_stride H W; a row-major [N, D] matrix is pixel_stride D, channel_stride 1.
    struct FeatureView
    {
        const float *data = nullptr;
        std::int64_t pixels = 0;
        int dimension = 0;
        std::int64_t pixel_stride = 0;
        std::int64_t channel_stride = 0;
    };

    /// \brief What the kernel computes, by a chunked matrix product on the features' device (any device, any
    /// float type): [N] for `features` [N, D] and `unit_prototypes` [K, D], K >= 1. The path for GPUs and for
    /// CPUs without AVX2.
    at::Tensor similarityByMatrixProduct(const at::Tensor &features, const at::Tensor &unit_prototypes);

    /// \brief True when this CPU runs the vector kernel (x86-64 with AVX2 and FMA); else
    /// maxCosineSimilarity() is not to be called and the caller uses a matrix product.
    bool hasVectorSimilarityKernel();

    /// \brief `out[n - first] = max_k <f_n, v_k> / max(|f_n|, 1e-12)` for pixels n in [first, last), where
    /// `unit_prototypes` is [prototype_count, dimension] row-major with unit rows. A feature with a NaN gives
    /// NaN; a zero feature gives 0. Requires hasVectorSimilarityKernel(), prototype_count >= 1.
    void maxCosineSimilarity(const FeatureView &features, std::int64_t first, std::int64_t last,
                             const float *unit_prototypes, int prototype_count, float *out);
}  // namespace trav::online::detail
