#include "DataParallel.h"

#include "TrainingSteps.h"

#include <ATen/ATen.h>
#include <torch/autograd.h>
#include <torch/serialize.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <sstream>

namespace trav::learning
{
    namespace
    {
        /// The device a collective's tensors live on: NCCL reduces CUDA tensors, Gloo here CPU ones.
        c10::Device collectiveDevice(const TrainingGroup &group)
        {
            return group.backend() == "nccl"
                       ? c10::Device(c10::kCUDA, static_cast<c10::DeviceIndex>(group.options().local_rank))
                       : c10::Device(c10::kCPU);
        }
    }  // namespace

    std::vector<std::size_t> padToWorld(std::vector<std::size_t> order, int world_size)
    {
        const std::size_t world = static_cast<std::size_t>(std::max(1, world_size));
        const std::size_t frames = order.size();
        for (std::size_t i = 0; frames > 0 && order.size() % world != 0; ++i)
            order.push_back(order[i % frames]);
        return order;
    }

    std::size_t stepsPerEpoch(std::size_t frames, int world_size, int batch_size)
    {
        const std::size_t global_batch = static_cast<std::size_t>(world_size) * static_cast<std::size_t>(batch_size);
        return (frames + global_batch - 1) / global_batch;
    }

    BatchShard shardOfStep(std::size_t frames, int world_size, int rank, int batch_size, std::size_t step)
    {
        const std::size_t world = static_cast<std::size_t>(world_size);
        const std::size_t first = step * world * static_cast<std::size_t>(batch_size);
        const std::size_t last = std::min(frames, first + world * static_cast<std::size_t>(batch_size));
        const std::size_t each = last > first ? (last - first) / world : 0;  // frames is a multiple of world
        BatchShard shard;
        shard.first = first + static_cast<std::size_t>(rank) * each;
        shard.last = shard.first + each;
        return shard;
    }

    at::Tensor sampleGlobalPixels(const at::Tensor &features, const at::Tensor &mask, int most, at::Generator &generator,
                                  TrainingGroup *group)
    {
        if (group == nullptr || group->worldSize() == 1)
            return samplePixels(features, mask, most, generator);
        const int world = group->worldSize();
        const int rank = group->rank();
        const at::Tensor ids = mask.nonzero().squeeze(1);
        const c10::Device device = collectiveDevice(*group);
        const auto long_options = at::TensorOptions().dtype(at::kLong);
        const std::vector<at::Tensor> counts = group->allgather(at::full({1}, ids.size(0), long_options.device(device)));
        std::vector<std::int64_t> offsets(static_cast<std::size_t>(world) + 1, 0);
        for (int r = 0; r < world; ++r)
            offsets[static_cast<std::size_t>(r) + 1] = offsets[static_cast<std::size_t>(r)] + counts[static_cast<std::size_t>(r)].item<std::int64_t>();
        const std::int64_t candidates = offsets.back();
        // The draw one process makes over the concatenated batch (samplePixels), on every rank alike.
        const at::Tensor pick = candidates <= most ? at::arange(candidates, long_options)
                                                   : at::randperm(candidates, generator, long_options).slice(0, 0, most);
        const auto picked = pick.accessor<std::int64_t, 1>();
        const std::int64_t draws = pick.size(0);
        std::vector<int> owner(static_cast<std::size_t>(draws));
        std::vector<std::int64_t> mine;
        std::vector<std::int64_t> picked_per_rank(static_cast<std::size_t>(world), 0);
        for (std::int64_t q = 0; q < draws; ++q)
        {
            const auto at = std::upper_bound(offsets.begin(), offsets.end(), picked[q]) - offsets.begin() - 1;
            owner[static_cast<std::size_t>(q)] = static_cast<int>(at);
            ++picked_per_rank[static_cast<std::size_t>(at)];
            if (at == rank)
                mine.push_back(picked[q] - offsets[static_cast<std::size_t>(rank)]);
        }
        const at::Tensor local_positions = at::tensor(mine, long_options);
        const at::Tensor own = features.index_select(0, ids.index_select(0, local_positions).to(features.device()));
        // All-gather needs one shape: pad every rank's rows to the largest count.
        const std::int64_t widest = *std::max_element(picked_per_rank.begin(), picked_per_rank.end());
        at::Tensor padded = at::zeros({widest, features.size(1)}, features.options().device(device).requires_grad(false));
        padded.slice(0, 0, own.size(0)).copy_(own.detach());
        const std::vector<at::Tensor> gathered = group->allgather(padded);
        std::vector<at::Tensor> pieces;
        for (int r = 0; r < world; ++r)
            pieces.push_back(r == rank ? own
                                       : gathered[static_cast<std::size_t>(r)]
                                             .slice(0, 0, picked_per_rank[static_cast<std::size_t>(r)])
                                             .to(features.device()));
        const at::Tensor by_rank = at::cat(pieces);
        // by_rank holds the draws grouped by rank (each rank's in draw order): put them back in draw order.
        std::vector<std::int64_t> draw_of_row(static_cast<std::size_t>(draws));
        std::iota(draw_of_row.begin(), draw_of_row.end(), 0);
        std::stable_sort(draw_of_row.begin(), draw_of_row.end(), [&](std::int64_t a, std::int64_t b) {
            return owner[static_cast<std::size_t>(a)] < owner[static_cast<std::size_t>(b)];
        });
        std::vector<std::int64_t> row_of_draw(static_cast<std::size_t>(draws));
        for (std::size_t row = 0; row < draw_of_row.size(); ++row)
            row_of_draw[static_cast<std::size_t>(draw_of_row[row])] = static_cast<std::int64_t>(row);
        return by_rank.index_select(0, at::tensor(row_of_draw, long_options).to(features.device()));
    }

    void allreduceGradients(const std::vector<at::Tensor> &parameters, TrainingGroup &group, std::size_t bucket_bytes)
    {
        at::NoGradGuard no_grad;
        std::vector<std::vector<at::Tensor>> buckets;
        std::size_t bytes = 0;
        for (auto p = parameters.rbegin(); p != parameters.rend(); ++p)
        {
            at::Tensor &grad = p->mutable_grad();
            if (!grad.defined())
                grad = at::zeros_like(*p);  // every rank must reduce the same buckets
            const std::size_t size = static_cast<std::size_t>(grad.numel()) * grad.element_size();
            const bool fits = !buckets.empty() && bytes + size <= bucket_bytes &&
                              buckets.back().front().scalar_type() == grad.scalar_type() &&
                              buckets.back().front().device() == grad.device();
            if (!fits)
            {
                buckets.emplace_back();
                bytes = 0;
            }
            buckets.back().push_back(grad);
            bytes += size;
        }
        std::vector<at::Tensor> flat;
        for (const auto &bucket : buckets)
        {
            std::vector<at::Tensor> views;
            for (const at::Tensor &grad : bucket)
                views.push_back(grad.reshape({-1}));
            flat.push_back(at::cat(views));
        }
        group.allreduceSum(flat);
        for (std::size_t b = 0; b < buckets.size(); ++b)
        {
            std::int64_t offset = 0;
            for (at::Tensor &grad : buckets[b])
            {
                grad.copy_(flat[b].slice(0, offset, offset + grad.numel()).view_as(grad));
                offset += grad.numel();
            }
        }
    }

    void broadcastModule(torch::nn::Module &module, TrainingGroup &group)
    {
        at::NoGradGuard no_grad;
        std::vector<at::Tensor> tensors;
        for (const at::Tensor &p : module.parameters())
            tensors.push_back(p.detach());
        for (const at::Tensor &b : module.buffers())
            tensors.push_back(b.detach());
        group.broadcast(tensors, 0);
    }

    void broadcastOptimizer(torch::optim::Adam &optimizer, TrainingGroup &group)
    {
        const c10::Device device = collectiveDevice(group);
        std::string bytes;
        if (group.rank() == 0)
        {
            std::ostringstream out;
            torch::save(optimizer, out);
            bytes = out.str();
        }
        std::vector<at::Tensor> size{at::full({1}, static_cast<std::int64_t>(bytes.size()),
                                              at::TensorOptions().dtype(at::kLong).device(device))};
        group.broadcast(size, 0);
        const std::int64_t count = size[0].item<std::int64_t>();
        at::Tensor data = at::zeros({count}, at::TensorOptions().dtype(at::kByte));
        if (group.rank() == 0)
            std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char *>(data.data_ptr<std::uint8_t>()));
        std::vector<at::Tensor> payload{data.to(device)};
        group.broadcast(payload, 0);
        if (group.rank() != 0)
        {
            const at::Tensor received = payload[0].cpu().contiguous();
            std::istringstream in(std::string(reinterpret_cast<const char *>(received.data_ptr<std::uint8_t>()),
                                              static_cast<std::size_t>(count)));
            torch::load(optimizer, in);
        }
    }

    std::vector<double> broadcastValues(std::vector<double> values, TrainingGroup &group)
    {
        std::vector<at::Tensor> tensor{
            at::tensor(values, at::TensorOptions().dtype(at::kDouble)).to(collectiveDevice(group))};
        group.broadcast(tensor, 0);
        const at::Tensor received = tensor[0].cpu();
        for (std::size_t i = 0; i < values.size(); ++i)
            values[i] = received[static_cast<std::int64_t>(i)].item<double>();
        return values;
    }

    namespace
    {
        /// y = (x - mean) / sqrt(var + eps) * weight + bias with mean and var over every rank's [N, H, W].
        struct SynchronisedBatchNormFunction : public torch::autograd::Function<SynchronisedBatchNormFunction>
        {
            static at::Tensor forward(torch::autograd::AutogradContext *context, const at::Tensor &x,
                                      const at::Tensor &weight, const at::Tensor &bias, TrainingGroup *group, double eps,
                                      at::Tensor mean_out, at::Tensor var_out)
            {
                const std::int64_t channels = x.size(1);
                // Sums in double: E[x^2] - E[x]^2 over a large batch cancels badly in float.
                std::vector<at::Tensor> stats{at::cat({at::sum(x, {0, 2, 3}, false, at::kDouble),
                                                       at::sum(x * x, {0, 2, 3}, false, at::kDouble),
                                                       at::full({1}, static_cast<double>(x.numel() / channels),
                                                                x.options().dtype(at::kDouble))})};
                group->allreduceSum(stats);
                const double count = stats[0][2 * channels].item<double>();
                const at::Tensor mean = stats[0].slice(0, 0, channels) / count;
                const at::Tensor var = (stats[0].slice(0, channels, 2 * channels) / count - mean * mean).clamp_min(0.0);
                mean_out.copy_(mean);
                var_out.copy_(var * (count / std::max(1.0, count - 1.0)));  // unbiased, for the running estimate
                const at::Tensor mean_x = mean.to(x.scalar_type()).view({1, channels, 1, 1});
                const at::Tensor invstd = (var + eps).rsqrt().to(x.scalar_type());
                context->save_for_backward({x, weight, mean_x, invstd});
                context->saved_data["count"] = count;
                context->saved_data["group"] = static_cast<std::int64_t>(reinterpret_cast<std::intptr_t>(group));
                return (x - mean_x) * (invstd * weight).view({1, channels, 1, 1}) + bias.view({1, channels, 1, 1});
            }

            static torch::autograd::variable_list backward(torch::autograd::AutogradContext *context,
                                                           torch::autograd::variable_list grad_outputs)
            {
                const auto saved = context->get_saved_variables();
                const at::Tensor &x = saved[0];
                const at::Tensor &weight = saved[1];
                const at::Tensor &mean_x = saved[2];
                const at::Tensor &invstd = saved[3];
                const double count = context->saved_data["count"].toDouble();
                auto *group = reinterpret_cast<TrainingGroup *>(static_cast<std::intptr_t>(context->saved_data["group"].toInt()));
                const std::int64_t channels = x.size(1);
                const at::Tensor dy = grad_outputs[0].contiguous();
                const at::Tensor xhat = (x - mean_x) * invstd.view({1, channels, 1, 1});
                const at::Tensor sum_dy = dy.sum({0, 2, 3});
                const at::Tensor sum_dy_xhat = (dy * xhat).sum({0, 2, 3});
                // The input gradient needs the sums over the global batch; the parameter gradients are this
                // rank's part (allreduceGradients sums them with the rest).
                std::vector<at::Tensor> global{at::cat({sum_dy, sum_dy_xhat})};
                group->allreduceSum(global);
                const at::Tensor mean_dy = (global[0].slice(0, 0, channels) / count).view({1, channels, 1, 1});
                const at::Tensor mean_dy_xhat = (global[0].slice(0, channels, 2 * channels) / count).view({1, channels, 1, 1});
                const at::Tensor dx = (dy - mean_dy - xhat * mean_dy_xhat) * (invstd * weight).view({1, channels, 1, 1});
                return {dx, sum_dy_xhat, sum_dy, at::Tensor(), at::Tensor(), at::Tensor(), at::Tensor()};
            }
        };
    }  // namespace

    at::Tensor synchronisedBatchNorm(const at::Tensor &x, torch::nn::BatchNorm2dImpl &norm, TrainingGroup &group)
    {
        const std::int64_t channels = x.size(1);
        const auto stats_options = x.options().dtype(at::kDouble).requires_grad(false);
        at::Tensor mean = at::empty({channels}, stats_options);
        at::Tensor var = at::empty({channels}, stats_options);
        const at::Tensor y = SynchronisedBatchNormFunction::apply(x, norm.weight, norm.bias, &group,
                                                                  norm.options.eps(), mean, var);
        // The running statistics as BatchNorm2d keeps them (momentum, or the cumulative mean without one).
        at::NoGradGuard no_grad;
        norm.num_batches_tracked.add_(1);
        const double momentum = norm.options.momentum().has_value()
                                    ? *norm.options.momentum()
                                    : 1.0 / static_cast<double>(norm.num_batches_tracked.item<std::int64_t>());
        norm.running_mean.mul_(1.0 - momentum).add_(mean.to(norm.running_mean.scalar_type()), momentum);
        norm.running_var.mul_(1.0 - momentum).add_(var.to(norm.running_var.scalar_type()), momentum);
        return y;
    }
}  // namespace trav::learning
