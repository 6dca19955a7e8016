// Data-parallel training (DistributedTraining.h) with 2 ranks over loopback (Gloo, CPU): each rank is a child
// process of this test executable running DistributedRank.DISABLED_RunsOneRankOfAJob with torchrun's environment.
#include "SyntheticBevData.h"

#include "DataParallel.h"

#include "trav/core/Error.h"
#include "trav/learning/DistributedTraining.h"
#include "trav/learning/ModelFiles.h"
#include "trav/learning/Trainer.h"
#include "trav/learning/TrainingConfig.h"
#include "trav/learning/TraversabilityModel.h"
#include "trav/learning/TraversabilityNet.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <sstream>
#include <thread>

extern char **environ;

namespace trav::learning
{
    namespace
    {
        namespace fs = std::filesystem;
        constexpr int kSize = 32;
        constexpr double kTimeoutS = 30.0;  // a rank gives up on its peers after this

        TrainingConfig tinyConfig()
        {
            TrainingConfig c;
            c.network.base_width = 8;
            c.network.feature_dim = 8;
            c.network.bev_rows = kSize;
            c.network.bev_cols = kSize;
            c.epochs = 1;
            c.batch_size = 2;
            c.learning_rate = 1e-3;
            c.train_fraction = 0.9;
            c.loss.cluster_counts = {2, 4};
            c.loss.queue_capacity = 512;
            c.loss.pixels_per_class = 64;  // fewer than a frame's labelled pixels: the draw spans the ranks
            c.loss.recluster_every_steps = 1;
            c.loss.warmup_epochs = 0;      // every term of eq. 12 from the first step
            c.loss.negative_prototypes = 2;
            c.loss.kmeans_iterations = 5;
            c.threads = 1;
            return c;
        }

        constexpr const char *kJobVariables[] = {"WORLD_SIZE", "RANK", "LOCAL_RANK", "LOCAL_WORLD_SIZE", "MASTER_ADDR",
                                                 "MASTER_PORT"};

        bool isJobVariable(const std::string &entry)
        {
            for (const char *name : kJobVariables)
                if (entry.rfind(std::string(name) + "=", 0) == 0)
                    return true;
            return false;
        }


        std::string readFile(const std::string &path)
        {
            std::ifstream in(path);
            std::stringstream text;
            text << in.rdbuf();
            return text.str();
        }

        /// What one rank reported (DistributedRank.DISABLED_RunsOneRankOfAJob's result file).
        struct RankReport
        {
            int exit_code = -1;
            std::string outcome;  ///< "trained", "distributed-error" or "input-error"
            std::uint64_t fingerprint = 0;
            double seconds = 0;
            std::int64_t steps = 0;
        };

        /// Runs `world` ranks of a job training `config` on `data` (rank 0 writes `out`); `extra` adds variables
        /// per rank. Kills the ranks and fails after `deadline_s`.
        std::vector<RankReport> runRanks(int world, const TrainingConfig &config, const std::string &data,
                                         const std::string &work, const std::map<int, std::string> &extra = {},
                                         double deadline_s = 240.0)
        {
            const std::string config_file = work + "/training.yaml";
            std::ofstream(config_file) << toYaml(config);
            const int port = freeLoopbackPort();
            std::vector<std::string> arguments{"trav_learning_tests",
                                               "--gtest_filter=DistributedRank.DISABLED_RunsOneRankOfAJob",
                                               "--gtest_also_run_disabled_tests"};
            std::vector<char *> argv;
            for (std::string &a : arguments)
                argv.push_back(a.data());
            argv.push_back(nullptr);
            std::vector<pid_t> pids;
            for (int rank = 0; rank < world; ++rank)
            {
                std::vector<std::string> environment;
                for (char **v = environ; *v != nullptr; ++v)
                    if (!isJobVariable(*v))
                        environment.emplace_back(*v);
                const std::string out = rank == 0 ? work + "/model" : work + "/model-of-rank-" + std::to_string(rank);
                for (const std::string &entry :
                     {"WORLD_SIZE=" + std::to_string(world), "RANK=" + std::to_string(rank),
                      "LOCAL_RANK=" + std::to_string(rank), "LOCAL_WORLD_SIZE=" + std::to_string(world),
                      std::string("MASTER_ADDR=127.0.0.1"), "MASTER_PORT=" + std::to_string(port),
                      "TRAV_TEST_CONFIG=" + config_file, "TRAV_TEST_DATA=" + data, "TRAV_TEST_OUT=" + out,
                      "TRAV_TEST_REPORT=" + work + "/rank" + std::to_string(rank) + ".txt"})
                    environment.push_back(entry);
                if (extra.count(rank) > 0)
                    environment.push_back(extra.at(rank));
                std::vector<char *> envp;
                for (std::string &e : environment)
                    envp.push_back(e.data());
                envp.push_back(nullptr);
                pid_t pid = 0;
                EXPECT_EQ(::posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), envp.data()), 0);
                pids.push_back(pid);
            }
            std::vector<RankReport> reports(static_cast<std::size_t>(world));
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(deadline_s);
            for (int rank = 0; rank < world; ++rank)
            {
                int status = 0;
                while (::waitpid(pids[static_cast<std::size_t>(rank)], &status, WNOHANG) == 0)
                {
                    if (std::chrono::steady_clock::now() > deadline)
                    {
                        for (const pid_t pid : pids)
                            ::kill(pid, SIGKILL);
                        ::waitpid(pids[static_cast<std::size_t>(rank)], &status, 0);
                        ADD_FAILURE() << "rank " << rank << " still ran after " << deadline_s << " s: killed";
                        break;
                    }
                    std::this_thread::sleep_for(std::chrono::milliseconds(20));
                }
                RankReport &report = reports[static_cast<std::size_t>(rank)];
                report.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
                std::istringstream text(readFile(work + "/rank" + std::to_string(rank) + ".txt"));
                text >> report.outcome >> report.fingerprint >> report.seconds >> report.steps;
            }
            return reports;
        }

        double maxAbsDifference(TraversabilityNet &a, TraversabilityNet &b)
        {
            double most = 0.0;
            const auto pa = a->named_parameters();
            for (const auto &p : b->named_parameters())
                most = std::max(most, (pa[p.key()] - p.value()).abs().max().item<double>());
            const auto ba = a->named_buffers();
            for (const auto &buffer : b->named_buffers())
                if (buffer.value().is_floating_point())
                    most = std::max(most, (ba[buffer.key()] - buffer.value()).abs().max().item<double>());
            return most;
        }

        double meanAbsDifference(TraversabilityNet &a, TraversabilityNet &b)
        {
            double sum = 0.0;
            double count = 0.0;
            const auto pa = a->named_parameters();
            for (const auto &p : b->named_parameters())
            {
                sum += (pa[p.key()] - p.value()).abs().sum().item<double>();
                count += static_cast<double>(p.value().numel());
            }
            return sum / count;
        }
    }  // namespace

    /// One rank of a job that a test below starts (never on its own: DISABLED_). Writes "outcome fingerprint
    /// seconds steps" to TRAV_TEST_REPORT. TRAV_TEST_DIE_AT_STEP=k: this rank is killed (SIGKILL) at its k-th step.
    TEST(DistributedRank, DISABLED_RunsOneRankOfAJob)
    {
        const char *config_file = std::getenv("TRAV_TEST_CONFIG");
        ASSERT_NE(config_file, nullptr) << "run by the DistributedTraining tests only";
        const DistributedOptions job = distributedOptionsFromEnvironment();
        DistributedOptions options = job;
        options.timeout_s = kTimeoutS;
        const char *die = std::getenv("TRAV_TEST_DIE_AT_STEP");
        const std::int64_t die_at = die != nullptr ? std::atoll(die) : -1;
        std::ofstream report(std::getenv("TRAV_TEST_REPORT"));
        const auto started = std::chrono::steady_clock::now();
        const auto seconds = [&] {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        };
        try
        {
            const auto group = TrainingGroup::connect(options, c10::Device(c10::kCPU));
            Trainer trainer(loadTrainingConfig(config_file), {std::getenv("TRAV_TEST_DATA")}, std::getenv("TRAV_TEST_OUT"),
                            "cpu", group);
            const TrainingResult result = trainer.run(false, [&](const TrainingProgress &p) {
                if (p.step == die_at)
                    ::raise(SIGKILL);
            });
            report << "trained " << result.weights_fingerprint << " " << seconds() << " " << result.steps << "\n";
        }
        catch (const DistributedError &e)
        {
            report << "distributed-error 0 " << seconds() << " 0\n" << e.what() << "\n";
        }
        catch (const InputError &e)
        {
            report << "input-error 0 " << seconds() << " 0\n" << e.what() << "\n";
        }
    }

    TEST(DistributedTraining, OneStepOfTwoRanksEqualsOneProcessTrainingTheGlobalBatch)
    {
        const std::string work = test::freshDir("ddp_one_step");
        const std::string data = test::writeSyntheticBevFolder(work + "/data", 10, kSize, 21);
        TrainingConfig config = tinyConfig();
        config.max_steps_per_epoch = 1;

        const std::vector<RankReport> ranks = runRanks(2, config, data, work);  // batch 2 on each rank
        ASSERT_EQ(ranks[0].outcome, "trained") << readFile(work + "/rank0.txt");
        ASSERT_EQ(ranks[1].outcome, "trained") << readFile(work + "/rank1.txt");
        EXPECT_EQ(ranks[0].steps, 1);
        EXPECT_EQ(ranks[0].fingerprint, ranks[1].fingerprint);

        TrainingConfig single = config;
        single.batch_size = 4;  // the global batch of the two ranks, in one process
        Trainer one_process(single, {data}, work + "/single");
        ASSERT_EQ(one_process.run(false).steps, 1);

        at::manual_seed(config.seed);
        TraversabilityNet initial(config.network);
        TraversabilityNet distributed = loadNetwork(work + "/model", c10::Device(c10::kCPU));
        TraversabilityNet alone = loadNetwork(work + "/single", c10::Device(c10::kCPU));
        // One Adam step moves a weight by up to the learning rate (1e-3), ~lr on average; the two runs agree to
        // float reassociation (convolutions of batch 2 vs 4, sums over ranks), which Adam's first step
        // (m / sqrt(v) ~ sign(g)) can turn into a rate-sized step only where a gradient is ~0.
        const double moved = meanAbsDifference(initial, alone);
        const double apart = maxAbsDifference(distributed, alone);
        std::cout << "one Adam step: mean |update| " << moved << ", runs apart by at most " << apart << " (mean "
                  << meanAbsDifference(distributed, alone) << ")\n";
        EXPECT_GT(moved, 0.3 * config.learning_rate);
        EXPECT_LT(meanAbsDifference(distributed, alone), 1e-3 * moved);
        EXPECT_LT(apart, 0.01 * config.learning_rate) << "moved " << moved;
    }

    TEST(DistributedTraining, TwoRanksEndWithTheSameWeightsAndRankZeroWritesALoadableModel)
    {
        const std::string work = test::freshDir("ddp_train");
        const std::string data = test::writeSyntheticBevFolder(work + "/data", 12, kSize, 5);
        TrainingConfig config = tinyConfig();
        config.epochs = 3;
        const std::vector<RankReport> ranks = runRanks(2, config, data, work);
        ASSERT_EQ(ranks[0].outcome, "trained") << readFile(work + "/rank0.txt");
        ASSERT_EQ(ranks[1].outcome, "trained") << readFile(work + "/rank1.txt");
        EXPECT_EQ(ranks[0].exit_code, 0);
        EXPECT_EQ(ranks[1].exit_code, 0);
        // 10 training frames, global batch 4: 3 steps an epoch (the order padded to 10, a multiple of 2).
        EXPECT_EQ(ranks[0].steps, 9);
        EXPECT_EQ(ranks[1].steps, 9);
        EXPECT_EQ(ranks[0].fingerprint, ranks[1].fingerprint);
        EXPECT_FALSE(fs::exists(work + "/model-of-rank-1")) << "only rank 0 writes";
        const TraversabilityModel model = TraversabilityModel::load(work + "/model");
        EXPECT_EQ(model.config().feature_dim, config.network.feature_dim);
        std::ifstream losses(work + "/model/losses.csv");
        int rows = 0;
        for (std::string line; std::getline(losses, line);)
            ++rows;
        EXPECT_EQ(rows, 1 + 9);
        EXPECT_TRUE(fs::is_regular_file(work + "/model/checkpoint/optimizer.pt"));
    }

    TEST(DistributedTraining, ARankKilledMidTrainingMakesTheOtherFailWithinTheTimeout)
    {
        const std::string work = test::freshDir("ddp_kill");
        const std::string data = test::writeSyntheticBevFolder(work + "/data", 12, kSize, 5);
        TrainingConfig config = tinyConfig();
        config.epochs = 50;
        const std::vector<RankReport> ranks = runRanks(2, config, data, work, {{1, "TRAV_TEST_DIE_AT_STEP=3"}}, 120.0);
        EXPECT_EQ(ranks[1].exit_code, 128 + SIGKILL);
        EXPECT_EQ(ranks[0].outcome, "distributed-error") << readFile(work + "/rank0.txt");
        EXPECT_LT(ranks[0].seconds, 60.0 + kTimeoutS);  // well under: a closed connection fails the next step at once
        EXPECT_NE(readFile(work + "/rank0.txt").find("rank 0 of 2"), std::string::npos);
    }

    TEST(DistributedTraining, ARankThatNeverArrivesFailsTheRendezvousWithinTheTimeout)
    {
        DistributedOptions options;
        options.world_size = 2;
        options.rank = 0;
        options.master_port = freeLoopbackPort();
        options.timeout_s = 1.0;
        const auto started = std::chrono::steady_clock::now();
        try
        {
            TrainingGroup::connect(options, c10::Device(c10::kCPU));
            FAIL() << "connected without rank 1";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("rank 0 of 2"), std::string::npos) << e.what();
        }
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 10.0);
    }

    TEST(DistributedTraining, APortInUseIsAnInputErrorNamingThePort)
    {
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in address{};
        address.sin_family = AF_INET;
        address.sin_addr.s_addr = htonl(INADDR_ANY);
        ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr *>(&address), sizeof address), 0);
        ASSERT_EQ(::listen(fd, 1), 0);
        socklen_t length = sizeof address;
        ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr *>(&address), &length), 0);
        DistributedOptions options;
        options.world_size = 2;
        options.master_port = ntohs(address.sin_port);
        options.timeout_s = 2.0;
        try
        {
            TrainingGroup::connect(options, c10::Device(c10::kCPU));
            ADD_FAILURE() << "served on a port in use";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find(":" + std::to_string(options.master_port)), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("port in use"), std::string::npos) << e.what();
        }
        ::close(fd);
    }

    TEST(DistributedTraining, RanksWithDifferentWorldSizesAreRefused)
    {
        const int port = freeLoopbackPort();
        const auto connect = [port](int world, int rank) {
            DistributedOptions options;
            options.world_size = world;
            options.rank = rank;
            options.master_port = port;
            options.timeout_s = 10.0;
            try
            {
                TrainingGroup::connect(options, c10::Device(c10::kCPU));
                return std::string("connected");
            }
            catch (const InputError &e)
            {
                return std::string(e.what());
            }
        };
        auto rank0 = std::async(std::launch::async, connect, 2, 0);
        auto rank1 = std::async(std::launch::async, connect, 3, 1);
        for (const std::string &message : {rank0.get(), rank1.get()})
            EXPECT_NE(message.find("rank 1 has WORLD_SIZE 3, rank 0 has 2"), std::string::npos) << message;
    }

    TEST(DistributedTraining, TheEnvironmentOfTorchrunDescribesTheJob)
    {
        for (const char *name : kJobVariables)
            ::unsetenv(name);
        EXPECT_FALSE(distributedOptionsFromEnvironment().distributed());
        ::setenv("WORLD_SIZE", "4", 1);
        ::setenv("RANK", "3", 1);
        ::setenv("LOCAL_RANK", "1", 1);
        ::setenv("LOCAL_WORLD_SIZE", "2", 1);
        ::setenv("MASTER_ADDR", "10.0.0.7", 1);
        ::setenv("MASTER_PORT", "29400", 1);
        const DistributedOptions job = distributedOptionsFromEnvironment();
        EXPECT_TRUE(job.distributed());
        EXPECT_EQ(job.world_size, 4);
        EXPECT_EQ(job.rank, 3);
        EXPECT_EQ(job.local_rank, 1);
        EXPECT_EQ(job.local_world_size, 2);
        EXPECT_EQ(job.master_address, "10.0.0.7");
        EXPECT_EQ(job.master_port, 29400);
        EXPECT_EQ(job.validate(), "");
        ::setenv("RANK", "4", 1);  // not below WORLD_SIZE
        EXPECT_THROW(distributedOptionsFromEnvironment(), InputError);
        ::setenv("RANK", "3", 1);
        ::setenv("MASTER_PORT", "70000", 1);
        EXPECT_THROW(distributedOptionsFromEnvironment(), InputError);
        ::unsetenv("MASTER_PORT");
        try
        {
            distributedOptionsFromEnvironment();
            ADD_FAILURE() << "no MASTER_PORT accepted";
        }
        catch (const InputError &e)
        {
            EXPECT_NE(std::string(e.what()).find("MASTER_PORT is missing"), std::string::npos) << e.what();
        }
        for (const char *name : kJobVariables)
            ::unsetenv(name);  // the other tests of this process run without a job
        DistributedOptions bad;
        bad.backend = "mpi";
        EXPECT_NE(bad.validate().find("backend"), std::string::npos);
        bad = {};
        bad.timeout_s = 0.0;
        EXPECT_NE(bad.validate().find("timeout_s"), std::string::npos);
    }

    TEST(DistributedTraining, EveryRankLoadsAnEqualContiguousPartOfEachGlobalBatch)
    {
        const std::vector<std::size_t> padded = padToWorld({7, 3, 5, 1, 9}, 2);
        EXPECT_EQ(padded, (std::vector<std::size_t>{7, 3, 5, 1, 9, 7}));  // repeated from the start
        EXPECT_EQ(stepsPerEpoch(padded.size(), 2, 2), 2u);                 // global batches of 4: 4 + 2
        const BatchShard first = shardOfStep(padded.size(), 2, 1, 2, 0);
        EXPECT_EQ(first.first, 2u);
        EXPECT_EQ(first.last, 4u);
        const BatchShard last0 = shardOfStep(padded.size(), 2, 0, 2, 1);
        const BatchShard last1 = shardOfStep(padded.size(), 2, 1, 2, 1);
        EXPECT_EQ(last0.first, 4u);
        EXPECT_EQ(last0.last, 5u);
        EXPECT_EQ(last1.first, 5u);
        EXPECT_EQ(last1.last, 6u);
        EXPECT_EQ(padToWorld({1, 2}, 1), (std::vector<std::size_t>{1, 2}));
    }
}  // namespace trav::learning
