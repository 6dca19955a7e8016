#pragma once
/// \file
/// \brief Data-parallel training on LibTorch's c10d: the ranks of one job, how a rank finds the others
/// (torchrun's environment: WORLD_SIZE, RANK, LOCAL_RANK, MASTER_ADDR, MASTER_PORT), and the collectives the
/// Trainer uses (Gloo on CPU tensors, NCCL on CUDA tensors when LibTorch was built with it).
///
/// What a distributed `Trainer` does with them (docs/ARCHITECTURE.md, "Distributed training"): rank 0's initial
/// weights are broadcast; each rank loads its shard of every global batch; the sampled pixel features of eq. 5-11
/// are gathered from all ranks, so every rank computes the loss of the *global* batch (the negatives of InfoNCE
/// and the queues of eq. 6 span all ranks, as MoCo / SimCLR gather theirs) and back-propagates through its own
/// pixels only; the gradients are summed over the ranks (the gradient of the global loss), in buckets; batch
/// normalisation is synchronised (its statistics are those of the global batch). The result equals one process
/// training the global batch, up to floating-point reassociation.

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include <memory>
#include <string>
#include <vector>

namespace trav::learning
{
    /// \brief Where this rank stands in a job and how it meets the others.
    struct DistributedOptions
    {
        int world_size = 1;                  ///< ranks in the job (>= 1); 1 = not distributed
        int rank = 0;                        ///< this rank, in [0, world_size)
        int local_rank = 0;                  ///< this rank on its machine (selects cuda:local_rank), >= 0
        int local_world_size = 1;            ///< ranks on this machine (shares the CPU cores), >= 1
        std::string master_address = "127.0.0.1";  ///< where rank 0 listens (host name or address)
        int master_port = 29500;             ///< rank 0's rendezvous port, in [1, 65535]
        std::string backend = "auto";        ///< auto (Gloo for CPU devices, NCCL for CUDA), gloo or nccl
        /// \brief Rendezvous and each collective give up after this [s] (> 0): a rank that died or never came
        /// makes the others fail with a message instead of hanging.
        double timeout_s = 300.0;
        bool sync_batch_norm = true;         ///< batch-norm statistics over the global batch (false: per rank)
        double bucket_mib = 25.0;            ///< gradients are all-reduced in flat buckets of about this [MiB] (> 0)

        /// \brief Empty when usable, else what is wrong (names the field).
        std::string validate() const;
        bool distributed() const
        {
            return world_size > 1;
        }
    };

    /// \brief The options torchrun's environment describes: WORLD_SIZE, RANK, LOCAL_RANK, LOCAL_WORLD_SIZE,
    /// MASTER_ADDR, MASTER_PORT. None set: `defaults` unchanged (one process). \throws InputError naming the
    /// variable when one is malformed, or when WORLD_SIZE > 1 and RANK, MASTER_ADDR or MASTER_PORT is missing.
    DistributedOptions distributedOptionsFromEnvironment(const DistributedOptions &defaults = {});

    /// \brief A loopback port nobody listens on now (the kernel's pick), for a one-machine job's rendezvous (as
    /// torchrun's standalone mode picks one). \throws InputError when no socket can be opened.
    int freeLoopbackPort();

    /// \brief Whether this build has the backend ("gloo", "nccl").
    bool distributedBackendAvailable(const std::string &backend);

    /// \brief The backend `options.backend` means for `device` ("auto": nccl for CUDA, gloo otherwise).
    std::string resolveBackend(const DistributedOptions &options, const c10::Device &device);

    /// \brief The ranks of one job, connected (c10d's TCPStore for the rendezvous, a ProcessGroupGloo or
    /// ProcessGroupNCCL for the collectives). Collectives block and are called by every rank in the same order;
    /// a peer that died, or one that does not answer within the timeout, makes them throw DistributedError.
    class TrainingGroup
    {
    public:
        /// \brief Meets the other ranks (rank 0 serves the store on master_port). \throws InputError for bad
        /// options, a backend this build lacks, a port in use, or ranks that did not all arrive within the timeout.
        static std::shared_ptr<TrainingGroup> connect(const DistributedOptions &options, const c10::Device &device);
        virtual ~TrainingGroup() = default;

        virtual int rank() const = 0;
        virtual int worldSize() const = 0;
        virtual const std::string &backend() const = 0;
        virtual const DistributedOptions &options() const = 0;

        /// \brief Element-wise sum over the ranks, in place, all tensors as one batch of operations.
        virtual void allreduceSum(std::vector<at::Tensor> &tensors) = 0;
        /// \brief Every rank's tensors become `root`'s (same shapes and types on every rank).
        virtual void broadcast(std::vector<at::Tensor> &tensors, int root) = 0;
        /// \brief Every rank's `tensor` (same shape and type on every rank), in rank order.
        virtual std::vector<at::Tensor> allgather(const at::Tensor &tensor) = 0;
        /// \brief Returns once every rank called it.
        virtual void barrier() = 0;
    };

    /// \brief A collective failed: a peer died, left, or did not answer within the timeout.
    class DistributedError : public std::runtime_error
    {
    public:
        explicit DistributedError(const std::string &message) : std::runtime_error(message)
        {
        }
    };
}  // namespace trav::learning
