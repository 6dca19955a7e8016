// trav_learning_benchmark: inference time of the traversability network on one 300 x 300 BEV (ResNet-18 and
// ResNet-34 variants; plain, inference mode, folded batch norm, channels-last, 1 and 2 threads), training
// throughput [BEVs/s] and peak RSS. A timed program rather than Google Benchmark: each line is one
// configuration, median of repeated runs after a warm-up. Results: docs/BENCHMARKS.md.
//   trav_learning_benchmark [--repeats N] [--train-steps N] [--feature-dims 8,16,32,64]
#include "trav/learning/Trainer.h"
#include "trav/learning/TraversabilityNet.h"

#include "learning/SyntheticBevData.h"

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace
{
    using namespace trav::learning;

    double peakRssMiB()
    {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
    }

    struct Timing
    {
        double median_ms;
        double min_ms;
    };

    Timing timeMs(int repeats, const std::function<void()> &f)
    {
        f();  // warm-up (allocations, oneDNN primitive caches)
        std::vector<double> ms;
        for (int i = 0; i < repeats; ++i)
        {
            const auto t0 = std::chrono::steady_clock::now();
            f();
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        return {ms[ms.size() / 2], ms.front()};
    }

    void inference(Backbone backbone, int feature_dim, int repeats, bool all_variants)
    {
        NetworkConfig config;
        config.backbone = backbone;
        config.base_width = 64;  // the standard ResNet widths (the paper's), as in the numbers recorded so far
        config.feature_dim = feature_dim;
        const at::Tensor bev = at::rand({1, 3, 300, 300});
        const std::string name = toString(backbone) + " D=" + std::to_string(feature_dim);
        const auto report = [&](const char *variant, int threads, Timing t) {
            std::printf("inference  %-16s %-36s threads %d  median %7.1f ms  min %7.1f ms\n", name.c_str(), variant,
                        threads, t.median_ms, t.min_ms);
        };
        for (int threads : {1, 2})
        {
            at::set_num_threads(threads);
            at::manual_seed(1);
            TraversabilityNet net(config);  // fresh, unfolded
            net->eval();
            if (all_variants)
            {
                report("eval, no_grad", threads, timeMs(repeats, [&] {
                           at::NoGradGuard g;
                           net->forward(bev);
                       }));
                report("eval, InferenceMode", threads, timeMs(repeats, [&] {
                           c10::InferenceMode g;
                           net->forward(bev);
                       }));
            }
            net->fuseBatchNorm();
            report("InferenceMode + folded BN", threads, timeMs(repeats, [&] {
                       c10::InferenceMode g;
                       net->forward(bev);
                   }));
            if (all_variants)
            {
                const at::Tensor last = bev.contiguous(at::MemoryFormat::ChannelsLast);
                report("InferenceMode + folded BN + ch-last", threads, timeMs(repeats, [&] {
                           c10::InferenceMode g;
                           net->forward(last);
                       }));
            }
        }
    }

    void training(Backbone backbone, int steps)
    {
        const std::string data = trav::learning::test::writeSyntheticBevFolder(
            trav::learning::test::freshDir("bench_data"), 4 * steps * 2, 300, 1);
        const std::string out = trav::learning::test::freshDir("bench_out");
        TrainingConfig config;
        config.network.backbone = backbone;
        config.network.base_width = 64;  // as in the numbers recorded so far
        config.epochs = 1;
        config.max_steps_per_epoch = steps;
        config.train_fraction = 0.6;
        at::set_num_threads(2);
        Trainer trainer(config, {data}, out);
        const TrainingResult result = trainer.run(false);
        std::printf("training   %-16s batch 4, 300 x 300, %d steps: %.2f BEVs/s (%.2f s/step), peak RSS %.0f MiB\n",
                    toString(backbone).c_str(), steps, result.bevs_per_second,
                    4.0 / std::max(1e-9, result.bevs_per_second), peakRssMiB());
        std::filesystem::remove_all(data);
        std::filesystem::remove_all(out);
    }
}  // namespace

int main(int argc, char **argv)
{
    int repeats = 15, train_steps = 4;
    std::vector<int> dims = {16};
    for (int i = 1; i + 1 < argc; i += 2)
    {
        if (!std::strcmp(argv[i], "--repeats"))
            repeats = std::max(1, std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--train-steps"))
            train_steps = std::max(0, std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--feature-dims"))
        {
            dims.clear();
            for (const char *p = argv[i + 1]; *p;)
            {
                dims.push_back(std::atoi(p));
                p = std::strchr(p, ',');
                if (!p)
                    break;
                ++p;
            }
        }
    }
    std::printf("LibTorch threads default %d; %s\n", at::get_num_threads(), at::get_parallel_info().c_str());
    for (Backbone backbone : {Backbone::ResNet18, Backbone::ResNet34})
        inference(backbone, 16, repeats, true);
    for (int d : dims)
        if (d != 16)
            inference(Backbone::ResNet18, d, repeats, false);
    std::printf("peak RSS after inference: %.0f MiB\n", peakRssMiB());
    if (train_steps > 0)
        for (Backbone backbone : {Backbone::ResNet18, Backbone::ResNet34})
            training(backbone, train_steps);
    return 0;
}
