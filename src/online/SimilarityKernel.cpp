#include "SimilarityKernel.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define TRAV_SIMILARITY_KERNEL_X86 1
#include <immintrin.h>
#endif

namespace trav::online::detail
{
    at::Tensor similarityByMatrixProduct(const at::Tensor &features, const at::Tensor &unit_prototypes)
    {
        const at::Tensor bank_t = unit_prototypes.to(features.device(), features.scalar_type()).t().contiguous();
        // max_k cos(f, v_k) = max_k (f . v_k) / |f| (the v_k are unit): the products of the raw features, the
        // norms divided out once per pixel. In row chunks: one [N, K] product of a whole BEV is a fresh 36 MB
        // allocation each frame, and its page faults cost ~15x the arithmetic on a CPU (measured: 100 ms vs 7 ms
        // for 90,000 x 32 x 100).
        constexpr std::int64_t kChunkRows = 4096;
        const std::int64_t rows = features.size(0);
        at::Tensor best = at::empty({rows}, features.options());
        for (std::int64_t start = 0; start < rows; start += kChunkRows)
        {
            const at::Tensor chunk = features.narrow(0, start, std::min(kChunkRows, rows - start));
            at::Tensor out = best.narrow(0, start, chunk.size(0));
            at::amax_out(out, at::mm(chunk, bank_t), {1});
        }
        const at::Tensor norms = features.norm(2, {1});
        return best.div_(norms.clamp_min(1e-12)).masked_fill_(norms.isfinite().logical_not(), std::numeric_limits<float>::quiet_NaN());
    }

#ifdef TRAV_SIMILARITY_KERNEL_X86
    namespace
    {
        // A GEMM-style register tile: 16 pixels (two 8-float registers) times 5 prototypes is 10 accumulators,
        // plus 2 feature registers, 1 broadcast and 2 running maxima: 15 of the 16 AVX2 registers. Per feature
        // dimension it issues 10 FMAs for 7 loads, so it is bound by FMA throughput, not by loads. The [N, K]
        // product never exists: each tile's dot products are folded into the running max at once.
        constexpr int kBlockPixels = 16;
        constexpr int kTilePrototypes = 5;

        int tileCount(int prototype_count)
        {
            return (prototype_count + kTilePrototypes - 1) / kTilePrototypes;
        }

        /// [tiles][dimension][kTilePrototypes]: one tile's weights of one dimension are adjacent, for the
        /// broadcasts. The last tile is padded with copies of the last prototype (a duplicate leaves a max alone).
        std::vector<float> packPrototypes(const float *unit_prototypes, int prototype_count, int dimension)
        {
            const int tiles = tileCount(prototype_count);
            std::vector<float> packed(static_cast<std::size_t>(tiles) * dimension * kTilePrototypes);
            for (int t = 0; t < tiles; ++t)
                for (int d = 0; d < dimension; ++d)
                    for (int j = 0; j < kTilePrototypes; ++j)
                    {
                        const int k = std::min(t * kTilePrototypes + j, prototype_count - 1);
                        packed[(static_cast<std::size_t>(t) * dimension + d) * kTilePrototypes + j] =
                            unit_prototypes[static_cast<std::size_t>(k) * dimension + d];
                    }
            return packed;
        }

        __attribute__((target("avx2,fma"))) void similarityAvx2(const FeatureView &features, std::int64_t first,
                                                                 std::int64_t last, const float *packed, int tiles,
                                                                 float *out)
        {
            const int dimension = features.dimension;
            // The block of pixels, [dimension][kBlockPixels], gathered once from whatever layout, then read
            // from L1 by every tile.
            std::vector<float> block(static_cast<std::size_t>(dimension) * kBlockPixels);
            alignas(32) float result[kBlockPixels];
            const __m256 infinity = _mm256_set1_ps(std::numeric_limits<float>::infinity());
            const __m256 smallest_norm = _mm256_set1_ps(1e-12F);
            const __m256 not_a_number = _mm256_set1_ps(std::numeric_limits<float>::quiet_NaN());
            for (std::int64_t start = first; start < last; start += kBlockPixels)
            {
                const int count = static_cast<int>(std::min<std::int64_t>(kBlockPixels, last - start));
                __m256 squares[2] = {_mm256_setzero_ps(), _mm256_setzero_ps()};
                for (int d = 0; d < dimension; ++d)
                {
                    float *row = block.data() + static_cast<std::size_t>(d) * kBlockPixels;
                    const float *source = features.data + start * features.pixel_stride + d * features.channel_stride;
                    if (features.pixel_stride == 1 && count == kBlockPixels)
                        std::copy(source, source + kBlockPixels, row);
                    else
                    {
                        for (int i = 0; i < count; ++i)
                            row[i] = source[i * features.pixel_stride];
                        std::fill(row + count, row + kBlockPixels, 0.0F);
                    }
                    for (int h = 0; h < 2; ++h)
                    {
                        const __m256 value = _mm256_loadu_ps(row + 8 * h);
                        squares[h] = _mm256_fmadd_ps(value, value, squares[h]);
                    }
                }
                __m256 best[2] = {_mm256_set1_ps(-std::numeric_limits<float>::infinity()),
                                  _mm256_set1_ps(-std::numeric_limits<float>::infinity())};
                for (int t = 0; t < tiles; ++t)
                {
                    const float *weights = packed + static_cast<std::size_t>(t) * dimension * kTilePrototypes;
                    __m256 dots[kTilePrototypes][2];
#pragma GCC unroll 5
                    for (int j = 0; j < kTilePrototypes; ++j)
                        dots[j][0] = dots[j][1] = _mm256_setzero_ps();
                    for (int d = 0; d < dimension; ++d)
                    {
                        const float *row = block.data() + static_cast<std::size_t>(d) * kBlockPixels;
                        const __m256 low = _mm256_loadu_ps(row), high = _mm256_loadu_ps(row + 8);
#pragma GCC unroll 5
                        for (int j = 0; j < kTilePrototypes; ++j)
                        {
                            const __m256 weight = _mm256_broadcast_ss(weights + d * kTilePrototypes + j);
                            dots[j][0] = _mm256_fmadd_ps(low, weight, dots[j][0]);
                            dots[j][1] = _mm256_fmadd_ps(high, weight, dots[j][1]);
                        }
                    }
#pragma GCC unroll 5
                    for (int j = 0; j < kTilePrototypes; ++j)
                    {
                        best[0] = _mm256_max_ps(best[0], dots[j][0]);
                        best[1] = _mm256_max_ps(best[1], dots[j][1]);
                    }
                }
                for (int h = 0; h < 2; ++h)
                {
                    const __m256 norm = _mm256_max_ps(_mm256_sqrt_ps(squares[h]), smallest_norm);
                    const __m256 cosine = _mm256_div_ps(best[h], norm);
                    // A feature with an infinite or NaN value has no direction: NaN, never a finite guess.
                    const __m256 finite = _mm256_cmp_ps(squares[h], infinity, _CMP_LT_OQ);
                    _mm256_store_ps(result + 8 * h, _mm256_blendv_ps(not_a_number, cosine, finite));
                }
                std::copy(result, result + count, out + (start - first));
            }
        }
    }  // namespace

    bool hasVectorSimilarityKernel()
    {
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    }

    void maxCosineSimilarity(const FeatureView &features, std::int64_t first, std::int64_t last,
                             const float *unit_prototypes, int prototype_count, float *out)
    {
        const std::vector<float> packed = packPrototypes(unit_prototypes, prototype_count, features.dimension);
        similarityAvx2(features, first, last, packed.data(), tileCount(prototype_count), out);
    }
#else
    bool hasVectorSimilarityKernel()
    {
        return false;
    }

    void maxCosineSimilarity(const FeatureView &, std::int64_t, std::int64_t, const float *, int, float *)
    {
        throw std::logic_error("maxCosineSimilarity: no vector kernel on this CPU (check hasVectorSimilarityKernel)");
    }
#endif
}  // namespace trav::online::detail
