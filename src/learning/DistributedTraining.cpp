#include "trav/learning/DistributedTraining.h"

#include "trav/core/Error.h"

#include <ATen/ATen.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <thread>

#if defined(TRAV_HAVE_C10D_GLOO) || defined(TRAV_HAVE_C10D_NCCL)
#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#endif
#ifdef TRAV_HAVE_C10D_GLOO
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#endif
#ifdef TRAV_HAVE_C10D_NCCL
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

namespace trav::learning
{
    std::string DistributedOptions::validate() const
    {
        std::ostringstream problem;
        if (world_size < 1)
            problem << "world_size " << world_size << " must be >= 1";
        else if (rank < 0 || rank >= world_size)
            problem << "rank " << rank << " must be in [0, world_size " << world_size << ")";
        else if (local_rank < 0)
            problem << "local_rank " << local_rank << " must be >= 0";
        else if (local_world_size < 1 || local_world_size > world_size)
            problem << "local_world_size " << local_world_size << " must be in [1, world_size " << world_size << "]";
        else if (master_port < 1 || master_port > 65535)
            problem << "master_port " << master_port << " must be in [1, 65535]";
        else if (master_address.empty())
            problem << "master_address is empty";
        else if (backend != "auto" && backend != "gloo" && backend != "nccl")
            problem << "backend '" << backend << "' must be auto, gloo or nccl";
        else if (!(timeout_s > 0.0) || !std::isfinite(timeout_s) || timeout_s > 86400.0)
            problem << "timeout_s " << timeout_s << " must be in (0, 86400]";
        else if (!(bucket_mib > 0.0) || !std::isfinite(bucket_mib) || bucket_mib > 4096.0)
            problem << "bucket_mib " << bucket_mib << " must be in (0, 4096]";
        return problem.str();
    }

    namespace
    {
        const char *environment(const char *name)
        {
            const char *value = std::getenv(name);
            return value != nullptr && *value != '\0' ? value : nullptr;
        }

        long integerVariable(const char *name, long low, long high)
        {
            const char *text = environment(name);
            char *end = nullptr;
            errno = 0;
            const long value = std::strtol(text, &end, 10);
            if (end == text || *end != '\0' || errno != 0 || value < low || value > high)
                throw InputError(std::string("environment variable ") + name + "='" + text +
                                 "': not an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
            return value;
        }
    }  // namespace

    DistributedOptions distributedOptionsFromEnvironment(const DistributedOptions &defaults)
    {
        DistributedOptions options = defaults;
        if (environment("WORLD_SIZE") == nullptr)
        {
            if (environment("RANK") != nullptr)
                throw InputError("environment variable RANK is set but WORLD_SIZE is not: a distributed job "
                                 "needs both (as torchrun sets them)");
            return options;
        }
        options.world_size = static_cast<int>(integerVariable("WORLD_SIZE", 1, 65536));
        if (options.world_size == 1)
        {
            options.rank = 0;
            return options;
        }
        for (const char *name : {"RANK", "MASTER_ADDR", "MASTER_PORT"})
            if (environment(name) == nullptr)
                throw InputError(std::string("environment variable ") + name + " is missing: WORLD_SIZE=" +
                                 std::to_string(options.world_size) + " asks for a distributed job, which needs "
                                 "RANK, MASTER_ADDR and MASTER_PORT too (as torchrun sets them)");
        options.rank = static_cast<int>(integerVariable("RANK", 0, options.world_size - 1));
        options.local_rank = environment("LOCAL_RANK") != nullptr
                                 ? static_cast<int>(integerVariable("LOCAL_RANK", 0, options.world_size - 1))
                                 : 0;
        options.local_world_size = environment("LOCAL_WORLD_SIZE") != nullptr
                                       ? static_cast<int>(integerVariable("LOCAL_WORLD_SIZE", 1, options.world_size))
                                       : 1;
        options.master_address = environment("MASTER_ADDR");
        options.master_port = static_cast<int>(integerVariable("MASTER_PORT", 1, 65535));
        return options;
    }

    int freeLoopbackPort()
    {
        const int socket_fd = ::socket(AF_INET, SOCK_STREAM, 0);
        if (socket_fd < 0)
            throw InputError(std::string("distributed training: cannot open a socket to pick a port (") +
                             std::strerror(errno) + ")");
        sockaddr_in address{};
        address.sin_family = AF_INET;
        address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        address.sin_port = 0;
        socklen_t length = sizeof address;
        const bool picked = ::bind(socket_fd, reinterpret_cast<sockaddr *>(&address), sizeof address) == 0 &&
                            ::getsockname(socket_fd, reinterpret_cast<sockaddr *>(&address), &length) == 0;
        const int error = errno;
        ::close(socket_fd);
        if (!picked)
            throw InputError(std::string("distributed training: cannot pick a free loopback port (") +
                             std::strerror(error) + ")");
        return ntohs(address.sin_port);
    }

    bool distributedBackendAvailable(const std::string &backend)
    {
#ifdef TRAV_HAVE_C10D_GLOO
        if (backend == "gloo")
            return true;
#endif
#ifdef TRAV_HAVE_C10D_NCCL
        if (backend == "nccl")
            return true;
#endif
        (void)backend;
        return false;
    }

    std::string resolveBackend(const DistributedOptions &options, const c10::Device &device)
    {
        if (options.backend != "auto")
            return options.backend;
        return device.is_cuda() ? "nccl" : "gloo";
    }

#if defined(TRAV_HAVE_C10D_GLOO) || defined(TRAV_HAVE_C10D_NCCL)
    namespace
    {
        /// One implementation for either backend: LibTorch 1.13's process groups derive from c10d::ProcessGroup,
        /// 2.x's from c10d::Backend, but both have these members, so the concrete type is held.
        template <class Group>
        class C10dTrainingGroup final : public TrainingGroup
        {
        public:
            C10dTrainingGroup(c10::intrusive_ptr<c10d::Store> store, c10::intrusive_ptr<Group> group,
                              DistributedOptions options, std::string backend)
                : store_(std::move(store)), group_(std::move(group)), options_(std::move(options)),
                  backend_(std::move(backend)),
                  timeout_(std::chrono::milliseconds(static_cast<long>(options_.timeout_s * 1000.0)))
            {
            }

            int rank() const override
            {
                return options_.rank;
            }
            int worldSize() const override
            {
                return options_.world_size;
            }
            const std::string &backend() const override
            {
                return backend_;
            }
            const DistributedOptions &options() const override
            {
                return options_;
            }

            void allreduceSum(std::vector<at::Tensor> &tensors) override
            {
                std::vector<c10::intrusive_ptr<c10d::Work>> pending;
                for (at::Tensor &tensor : tensors)
                {
                    std::vector<at::Tensor> one{tensor};
                    pending.push_back(call("all-reduce", [&] { return group_->allreduce(one); }));
                }
                for (auto &work : pending)
                    wait("all-reduce", work);
            }

            void broadcast(std::vector<at::Tensor> &tensors, int root) override
            {
                c10d::BroadcastOptions how;
                how.rootRank = root;
                std::vector<c10::intrusive_ptr<c10d::Work>> pending;
                for (at::Tensor &tensor : tensors)
                {
                    std::vector<at::Tensor> one{tensor};
                    pending.push_back(call("broadcast", [&] { return group_->broadcast(one, how); }));
                }
                for (auto &work : pending)
                    wait("broadcast", work);
            }

            std::vector<at::Tensor> allgather(const at::Tensor &tensor) override
            {
                std::vector<at::Tensor> input{tensor.contiguous()};
                std::vector<std::vector<at::Tensor>> output(1);
                for (int r = 0; r < options_.world_size; ++r)
                    output[0].push_back(at::empty_like(input[0]));
                wait("all-gather", call("all-gather", [&] { return group_->allgather(output, input); }));
                return output[0];
            }

            void barrier() override
            {
                // A one-element all-reduce: c10d's barrier() on NCCL needs the device the group guesses.
                at::Tensor token = at::zeros({1}, at::TensorOptions().device(device()));
                std::vector<at::Tensor> one{token};
                allreduceSum(one);
            }

        private:
            c10::Device device() const
            {
                return backend_ == "nccl" ? c10::Device(c10::kCUDA, static_cast<c10::DeviceIndex>(options_.local_rank))
                                          : c10::Device(c10::kCPU);
            }

            template <class Launch>
            c10::intrusive_ptr<c10d::Work> call(const char *what, Launch launch)
            {
                try
                {
                    return launch();
                }
                catch (const std::exception &e)
                {
                    throw DistributedError(failure(what, e.what()));
                }
            }

            void wait(const char *what, const c10::intrusive_ptr<c10d::Work> &work)
            {
                try
                {
                    if (!work->wait(timeout_))
                        throw DistributedError(failure(what, "timed out"));
                }
                catch (const DistributedError &)
                {
                    throw;
                }
                catch (const std::exception &e)
                {
                    throw DistributedError(failure(what, e.what()));
                }
            }

            std::string failure(const char *what, const std::string &why) const
            {
                std::ostringstream message;
                message << "distributed training, rank " << options_.rank << " of " << options_.world_size << " ("
                        << backend_ << "): " << what << " failed: a peer died, left or did not answer within "
                        << options_.timeout_s << " s (" << why << ")";
                return message.str();
            }

            c10::intrusive_ptr<c10d::Store> store_;
            c10::intrusive_ptr<Group> group_;
            DistributedOptions options_;
            std::string backend_;
            std::chrono::milliseconds timeout_;
        };

        std::string where(const DistributedOptions &options)
        {
            return "rank " + std::to_string(options.rank) + " of " + std::to_string(options.world_size) + " at " +
                   options.master_address + ":" + std::to_string(options.master_port);
        }

        std::vector<std::uint8_t> bytesOf(const std::string &text)
        {
            return std::vector<std::uint8_t>(text.begin(), text.end());
        }

        /// Every rank publishes its world size; rank 0 compares them with its own and publishes the verdict, so a
        /// job whose ranks disagree fails at once with a message instead of timing out in the process group.
        void requireSameWorldSize(c10d::Store &store, const DistributedOptions &options)
        {
            std::string verdict;
            try
            {
                store.set("world_size/" + std::to_string(options.rank), bytesOf(std::to_string(options.world_size)));
                if (options.rank == 0)
                {
                    verdict = "ok";
                    for (int r = 1; r < options.world_size && verdict == "ok"; ++r)
                    {
                        const std::vector<std::uint8_t> theirs = store.get("world_size/" + std::to_string(r));
                        const std::string text(theirs.begin(), theirs.end());
                        if (text != std::to_string(options.world_size))
                            verdict = "rank " + std::to_string(r) + " has WORLD_SIZE " + text + ", rank 0 has " +
                                      std::to_string(options.world_size);
                    }
                    store.set("world_size/verdict", bytesOf(verdict));
                    // Rank 0 serves the store: on a mismatch it fails, and its store with it, only once the others
                    // have read why (or the timeout passed).
                    const auto deadline = std::chrono::steady_clock::now() +
                                          std::chrono::milliseconds(static_cast<long>(options.timeout_s * 1000.0));
                    while (verdict != "ok" && store.add("world_size/read", 0) < options.world_size - 1 &&
                           std::chrono::steady_clock::now() < deadline)
                        std::this_thread::sleep_for(std::chrono::milliseconds(5));
                }
                else
                {
                    const std::vector<std::uint8_t> text = store.get("world_size/verdict");
                    verdict.assign(text.begin(), text.end());
                    store.add("world_size/read", 1);
                }
            }
            catch (const std::exception &e)
            {
                throw InputError("distributed training, " + where(options) + ": the ranks did not all arrive within " +
                                 std::to_string(options.timeout_s) + " s (" + e.what() + ")");
            }
            if (verdict != "ok")
                throw InputError("distributed training, " + where(options) + ": the world sizes do not match (" +
                                 verdict + ")");
        }
    }  // namespace

    std::shared_ptr<TrainingGroup> TrainingGroup::connect(const DistributedOptions &options, const c10::Device &device)
    {
        throwIfInvalid(options, "distributed training");
        const std::string backend = resolveBackend(options, device);
        if (!distributedBackendAvailable(backend))
            throw InputError("distributed training: backend '" + backend + "' is not in this build (" +
                             (backend == "gloo" ? std::string("install libgloo-dev and rebuild")
                                                : std::string("NCCL needs a LibTorch built with CUDA and NCCL")) +
                             ")");
        if (backend == "nccl" && !device.is_cuda())
            throw InputError("distributed training: backend nccl needs a CUDA device, not " + device.str());
        const auto timeout = std::chrono::milliseconds(static_cast<long>(options.timeout_s * 1000.0));
        c10::intrusive_ptr<c10d::Store> store;
        try
        {
            c10d::TCPStoreOptions store_options;
            store_options.port = static_cast<std::uint16_t>(options.master_port);
            store_options.isServer = options.rank == 0;
            store_options.numWorkers = static_cast<std::size_t>(options.world_size);
            store_options.waitWorkers = true;
            store_options.timeout = timeout;
            store = c10::make_intrusive<c10d::TCPStore>(options.master_address, store_options);
        }
        catch (const std::exception &e)
        {
            throw InputError("distributed training, " + where(options) + ": the rendezvous failed (" +
                             (options.rank == 0 ? "is the port in use? " : "is rank 0 running? ") + e.what() + ")");
        }
        // Each job's keys under its own prefix, as torch.distributed does for its default group.
        store = c10::make_intrusive<c10d::PrefixStore>("trav/", store);
        requireSameWorldSize(*store, options);
        try
        {
#ifdef TRAV_HAVE_C10D_GLOO
            if (backend == "gloo")
            {
                auto gloo_options = c10d::ProcessGroupGloo::Options::create(timeout);
                // The interface that reaches the master: loopback for a local job, the host's otherwise.
                const bool local = options.master_address == "127.0.0.1" || options.master_address == "localhost";
                gloo_options->devices.push_back(local ? c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1")
                                                      : c10d::ProcessGroupGloo::createDefaultDevice());
                auto group = c10::make_intrusive<c10d::ProcessGroupGloo>(store, options.rank, options.world_size,
                                                                         gloo_options);
                return std::make_shared<C10dTrainingGroup<c10d::ProcessGroupGloo>>(store, group, options, backend);
            }
#endif
#ifdef TRAV_HAVE_C10D_NCCL
            if (backend == "nccl")
            {
                auto nccl_options = c10d::ProcessGroupNCCL::Options::create();
                nccl_options->timeout = timeout;
                auto group = c10::make_intrusive<c10d::ProcessGroupNCCL>(store, options.rank, options.world_size,
                                                                         nccl_options);
                return std::make_shared<C10dTrainingGroup<c10d::ProcessGroupNCCL>>(store, group, options, backend);
            }
#endif
        }
        catch (const std::exception &e)
        {
            throw InputError("distributed training, " + where(options) + ": the " + backend +
                             " process group did not form (" + e.what() + ")");
        }
        throw InputError("distributed training: backend '" + backend + "' is not in this build");
    }
#else
    std::shared_ptr<TrainingGroup> TrainingGroup::connect(const DistributedOptions &options, const c10::Device &device)
    {
        throwIfInvalid(options, "distributed training");
        throw InputError("distributed training: this trav was built without c10d's Gloo or NCCL backend "
                         "(install libgloo-dev, then configure and build again); backend '" +
                         resolveBackend(options, device) + "' asked for");
    }
#endif
}  // namespace trav::learning
