// The communication of one data-parallel training step (DistributedTraining.h), measured between 2 local ranks
// over loopback (Gloo): the gradient all-reduce of a config's network (allreduceGradients, 25 MiB buckets) and
// the small all-reduces of synchronised batch norm (one per batch-norm layer forward, one backward).
//   trav_collectives_benchmark CONFIG.yaml [REPEATS]     (docs/BENCHMARKS.md, "Data-parallel training")
#include "DataParallel.h"

#include "trav/learning/DistributedTraining.h"
#include "trav/learning/TrainingConfig.h"
#include "trav/learning/TraversabilityNet.h"

#include <ATen/ATen.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
    using namespace trav::learning;

    double median(std::vector<double> values)
    {
        std::sort(values.begin(), values.end());
        return values[values.size() / 2];
    }

    int runRank(int rank, int port, const TrainingConfig &config, int repeats)
    {
        DistributedOptions options;
        options.world_size = 2;
        options.rank = rank;
        options.master_port = port;
        options.timeout_s = 60.0;
        const auto group = TrainingGroup::connect(options, c10::Device(c10::kCPU));
        at::set_num_threads(1);
        TraversabilityNet net(config.network);
        std::vector<at::Tensor> parameters = net->parameters();
        std::size_t bytes = 0;
        for (at::Tensor &p : parameters)
        {
            p.mutable_grad() = at::ones_like(p);
            bytes += static_cast<std::size_t>(p.numel()) * p.element_size();
        }
        const auto bucket = static_cast<std::size_t>(options.bucket_mib * 1024.0 * 1024.0);
        std::vector<double> gradient_ms;
        for (int i = 0; i < repeats + 1; ++i)
        {
            group->barrier();
            const auto start = std::chrono::steady_clock::now();
            allreduceGradients(parameters, *group, bucket);
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
            if (i > 0)  // the first sets up the pairs' buffers
                gradient_ms.push_back(ms);
        }
        // Synchronised batch norm: one all-reduce of 2C + 1 doubles per layer forward, 2C floats backward.
        std::vector<int> channels;
        for (const auto &module : net->named_modules())
            if (const auto *norm = module.value()->as<torch::nn::BatchNorm2dImpl>())
                channels.push_back(static_cast<int>(norm->options.num_features()));
        std::vector<double> norm_ms;
        std::size_t norm_bytes = 0;
        for (int i = 0; i < repeats + 1; ++i)
        {
            group->barrier();
            const auto start = std::chrono::steady_clock::now();
            norm_bytes = 0;
            for (const int c : channels)
            {
                std::vector<at::Tensor> forward{at::zeros({2 * c + 1}, at::TensorOptions().dtype(at::kDouble))};
                group->allreduceSum(forward);
                std::vector<at::Tensor> backward{at::zeros({2 * c})};
                group->allreduceSum(backward);
                norm_bytes += static_cast<std::size_t>(2 * c + 1) * 8 + static_cast<std::size_t>(2 * c) * 4;
            }
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
            if (i > 0)
                norm_ms.push_back(ms);
        }
        if (rank == 0)
        {
            std::printf("network: %s, base width %d, D %d: %zu parameters\n", toString(config.network.backbone).c_str(),
                        config.network.base_width, config.network.feature_dim, bytes / 4);
            std::printf("gradient all-reduce: %.2f MiB per step, median %.2f ms (%.2f GB/s of gradient), %d repeats\n",
                        static_cast<double>(bytes) / 1048576.0, median(gradient_ms),
                        static_cast<double>(bytes) / (median(gradient_ms) * 1e6), repeats);
            std::printf("synchronised batch norm: %zu layers, %zu all-reduces, %.1f KiB per step, median %.2f ms\n",
                        channels.size(), 2 * channels.size(), static_cast<double>(norm_bytes) / 1024.0, median(norm_ms));
        }
        group->barrier();
        return 0;
    }
}  // namespace

int main(int argc, char **argv)
{
    if (argc < 2)
    {
        std::fprintf(stderr, "usage: %s CONFIG.yaml [REPEATS]\n", argv[0]);
        return 2;
    }
    const TrainingConfig config = loadTrainingConfig(argv[1]);
    const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 20;
    const int port = freeLoopbackPort();
    const pid_t child = ::fork();
    if (child == 0)
        return runRank(1, port, config, repeats);
    const int result = runRank(0, port, config, repeats);
    int status = 0;
    ::waitpid(child, &status, 0);
    return result != 0 ? result : (WIFEXITED(status) ? WEXITSTATUS(status) : 3);
}
