// trav::online micro-benchmarks (issue 5's target: prototype update + similarity for 90,000 pixels and 100
// prototypes <= 5 ms): PrototypeBank::similarity over a whole 300 x 300 BEV of D-dimensional features, and one
// frame's CRP update with the cost layer's default 256 wheel samples. `--allocator-tuning` runs after
// online::keepFreedMemoryForReuse(), as `trav` does.
#include "trav/online/AllocatorTuning.h"
#include "trav/online/PrototypeBank.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

#include <cstring>

namespace
{
    using trav::online::PrototypeBank;

    at::Tensor unitRows(std::int64_t rows, std::int64_t dimension, std::uint64_t seed)
    {
        at::Generator generator = at::detail::createCPUGenerator(seed);
        const at::Tensor values = at::randn({rows, dimension}, generator, at::kFloat);
        return values / values.norm(2, {1}, true);
    }

    /// A bank of `prototypes` random unit vectors (alpha below any similarity: every sample updates one).
    PrototypeBank bankOf(std::int64_t prototypes, std::int64_t dimension)
    {
        trav::online::PrototypeBankOptions options;
        options.new_prototype_similarity = -0.99;
        options.capacity = static_cast<int>(prototypes);
        return PrototypeBank(unitRows(prototypes, dimension, 1), options);
    }

    /// Arguments: D, prototypes, layout (0: row-major [N, D]; 1: a network's [D, H, W] output viewed as
    /// [N, D], what the live cost layer passes).
    void BM_PrototypeSimilarity(benchmark::State &state)
    {
        at::set_num_threads(1);
        const std::int64_t dimension = state.range(0), prototypes = state.range(1);
        const PrototypeBank bank = bankOf(prototypes, dimension);
        const at::Tensor rows = unitRows(300 * 300, dimension, 2);
        const at::Tensor features = state.range(2) == 1 ? rows.t().contiguous().t() : rows;
        for (auto _ : state)
            benchmark::DoNotOptimize(bank.similarity(features));
    }
    BENCHMARK(BM_PrototypeSimilarity)
        ->ArgNames({"D", "K", "channel_major"})
        ->Args({16, 100, 1})
        ->Args({16, 100, 0})
        ->Args({32, 100, 1})
        ->Args({16, 400, 1})
        ->Unit(benchmark::kMillisecond);

    void BM_PrototypeObserve(benchmark::State &state)
    {
        const std::int64_t dimension = state.range(0), prototypes = state.range(1);
        PrototypeBank bank = bankOf(prototypes, dimension);
        const at::Tensor samples = unitRows(256, dimension, 3);
        for (auto _ : state)
            benchmark::DoNotOptimize(bank.observe(samples));
    }
    BENCHMARK(BM_PrototypeObserve)->Args({16, 100})->Args({32, 100})->Unit(benchmark::kMillisecond);
}  // namespace

int main(int argc, char **argv)
{
    for (int i = 1; i < argc; ++i)
        if (std::strcmp(argv[i], "--allocator-tuning") == 0)
        {
            trav::online::keepFreedMemoryForReuse();
            std::memmove(argv + i, argv + i + 1, sizeof(char *) * static_cast<std::size_t>(argc - i));
            --argc;
            break;
        }
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
