// trav as processes (docs/RELIABILITY.md, "Interruption" and "All or nothing"; README "Training on several GPUs or
// machines"): SIGINT / SIGTERM stop a command at its next progress step with exit 130 and nothing left behind;
// kill -9 leaves only the hidden staging folder, which the next command writing the same --out removes; a full disk
// is an error naming the file; `trav train --nproc 2` trains, resumes and stops as a job of 2 local ranks.
#include "CliRunner.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

extern char **environ;

namespace trav
{
    namespace
    {
        namespace fs = std::filesystem;
        using Clock = std::chrono::steady_clock;

        /// execv's view of `words` (which must outlive it).
        std::vector<char *> argvOf(std::vector<std::string> &words)
        {
            std::vector<char *> argv;
            for (std::string &w : words)
                argv.push_back(w.data());
            argv.push_back(nullptr);
            return argv;
        }

        /// trav with `arguments`, its output discarded; returns its pid.
        pid_t startTrav(const std::vector<std::string> &arguments)
        {
            std::vector<std::string> words{TRAV_CLI};
            words.insert(words.end(), arguments.begin(), arguments.end());
            std::vector<char *> argv = argvOf(words);
            posix_spawn_file_actions_t files;
            posix_spawn_file_actions_init(&files);
            posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
            posix_spawn_file_actions_addopen(&files, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
            pid_t pid = 0;
            EXPECT_EQ(::posix_spawn(&pid, TRAV_CLI, &files, nullptr, argv.data(), environ), 0);
            posix_spawn_file_actions_destroy(&files);
            return pid;
        }

        /// trav with `arguments` under a file size limit of `bytes` (RLIMIT_FSIZE, SIGXFSZ ignored: a write past it
        /// fails with EFBIG, as on a full disk); waits for it; its exit code and what it said.
        test::CliOutcome runTravWithFileSizeLimit(const std::vector<std::string> &arguments, rlim_t bytes)
        {
            const std::string log = (fs::temp_directory_path() / ("trav_fsize_" + std::to_string(::getpid()) + ".log")).string();
            std::vector<std::string> words{TRAV_CLI};
            words.insert(words.end(), arguments.begin(), arguments.end());
            std::vector<char *> argv = argvOf(words);
            const pid_t pid = ::fork();
            if (pid == 0)
            {
                const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
                ::dup2(fd, STDOUT_FILENO);
                ::dup2(fd, STDERR_FILENO);
                const rlimit limit{bytes, bytes};
                ::setrlimit(RLIMIT_FSIZE, &limit);
                ::signal(SIGXFSZ, SIG_IGN);
                ::execv(TRAV_CLI, argv.data());
                ::_exit(127);
            }
            test::CliOutcome outcome;
            int status = 0;
            ::waitpid(pid, &status, 0);
            outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            std::ifstream in(log);
            outcome.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
            fs::remove(log);
            return outcome;
        }

        /// Waits up to `seconds` for `condition`; false when it never held.
        bool waitFor(const std::function<bool()> &condition, double seconds)
        {
            const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
            while (!condition())
            {
                if (Clock::now() > deadline)
                    return false;
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
            return true;
        }

        /// The exit code of `pid` (128 + signal when killed), or -1 after `seconds` (then it is killed).
        int exitCodeWithin(pid_t pid, double seconds)
        {
            int status = 0;
            const bool ended = waitFor([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, seconds);
            if (!ended)
            {
                ::kill(pid, SIGKILL);
                ::waitpid(pid, &status, 0);
                return -1;
            }
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }

        fs::path stagingOf(const fs::path &out, pid_t pid)
        {
            return out.parent_path() / ("." + out.filename().string() + ".partial-" + std::to_string(pid));
        }

        std::size_t filesIn(const fs::path &dir)
        {
            std::error_code error;
            if (!fs::is_directory(dir, error))
                return 0;
            std::size_t count = 0;
            for (auto it = fs::recursive_directory_iterator(dir, error); !error && it != fs::recursive_directory_iterator();
                 it.increment(error))
                ++count;
            return count;
        }

        struct Scratch
        {
            Scratch() : dir(fs::temp_directory_path() / ("trav_interruption_" + std::to_string(::getpid())))
            {
                fs::remove_all(dir);
                fs::create_directories(dir);
            }
            ~Scratch()
            {
                std::error_code error;
                fs::remove_all(dir, error);
            }
            fs::path dir;
        };

        /// A tiny network (RGB, base width 4, D 8: seconds to train) with this `training:` section.
        std::string tinyConfig(const std::string &training)
        {
            return "network: {backbone: resnet18, input_channels: rgb, feature_dim: 8, base_width: 4, bev_rows: 300,"
                   " bev_cols: 300, resolution: 0.2}\n"
                   "loss: {cluster_counts: [2, 4], queue_capacity: 256, pixels_per_class: 32, warmup_epochs: 1}\n"
                   "training: " + training + "\n";
        }

        /// Simulates `frames` sweeps into <dir>/drive and builds <dir>/data from them; false (with a failure) if not.
        bool writeDriveAndDataset(const fs::path &dir, int frames)
        {
            const test::CliOutcome simulated = test::runTrav("simulate --scenario offroad-summer --seed 4 --frames " +
                                                             std::to_string(frames) + " --lidar-beams 16 --out " +
                                                             (dir / "drive").string());
            EXPECT_EQ(simulated.exit_code, 0) << simulated.output;
            const test::CliOutcome built = test::runTrav("bev --drive " + (dir / "drive").string() + " --out " +
                                                         (dir / "data").string());
            EXPECT_EQ(built.exit_code, 0) << built.output;
            return simulated.exit_code == 0 && built.exit_code == 0;
        }

        const std::vector<std::string> kLongDrive{"simulate", "--scenario", "offroad-summer", "--seed", "3",
                                                  "--frames", "5000", "--lidar-beams", "16", "--out"};
    }  // namespace

    TEST(Interruption, SigintAndSigtermStopAtTheNextFrameWithExit130AndLeaveNothing)
    {
        const Scratch scratch;
        for (const int signal_number : {SIGINT, SIGTERM})
        {
            const fs::path out = scratch.dir / ("drive_" + std::to_string(signal_number));
            std::vector<std::string> arguments = kLongDrive;
            arguments.push_back(out.string());
            const pid_t pid = startTrav(arguments);
            const fs::path staging = stagingOf(out, pid);
            ASSERT_TRUE(waitFor([&] { return filesIn(staging) >= 8; }, 60.0)) << "no frames in " << staging;
            ::kill(pid, signal_number);
            EXPECT_EQ(exitCodeWithin(pid, 30.0), 130) << "signal " << signal_number;
            EXPECT_FALSE(fs::exists(out)) << out;
            EXPECT_FALSE(fs::exists(staging)) << staging;
        }
    }

    TEST(Interruption, AKilledCommandLeavesOnlyItsStagingFolderWhichTheNextRunRemoves)
    {
        const Scratch scratch;
        const fs::path out = scratch.dir / "drive";
        std::vector<std::string> arguments = kLongDrive;
        arguments.push_back(out.string());
        const pid_t pid = startTrav(arguments);
        const fs::path staging = stagingOf(out, pid);
        ASSERT_TRUE(waitFor([&] { return filesIn(staging) >= 8; }, 60.0)) << "no frames in " << staging;
        ::kill(pid, SIGKILL);
        EXPECT_EQ(exitCodeWithin(pid, 30.0), 128 + SIGKILL);
        EXPECT_FALSE(fs::exists(out));
        EXPECT_TRUE(fs::is_directory(staging)) << "kill -9 cannot clean up: the hidden staging folder stays";

        const test::CliOutcome again =
            test::runTrav("simulate --scenario offroad-summer --seed 3 --frames 2 --lidar-beams 16 --out " + out.string());
        ASSERT_EQ(again.exit_code, 0) << again.output;
        EXPECT_TRUE(fs::is_regular_file(out / "trav.complete"));
        EXPECT_FALSE(fs::exists(staging)) << "the staging folder of a process that is gone is removed";
    }

    // A full disk (here: a file size limit, the same failed write) is an error naming the file, exit 2, and the
    // staged output is removed, for every command that writes a folder (LibTorch's archive writer aborted the
    // process on a failed write before trav serialised weights to memory first: src/learning/AtomicWrite.h).
    TEST(Interruption, AFullDiskIsAnErrorNamingTheFileAndLeavesNothing)
    {
        const Scratch scratch;
        const auto at = [&](const std::string &name) { return (scratch.dir / name).string(); };
        const auto expectNothingLeft = [&](const std::string &name) {
            for (const auto &entry : fs::directory_iterator(scratch.dir))
                EXPECT_NE(entry.path().filename().string().rfind("." + name + ".partial-", 0), 0u) << entry.path();
            EXPECT_FALSE(fs::exists(at(name))) << name;
        };
        test::CliOutcome outcome = runTravWithFileSizeLimit(
            {"simulate", "--scenario", "offroad-summer", "--seed", "4", "--frames", "6", "--lidar-beams", "16", "--out",
             at("full_drive")},
            100 * 1024);
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_NE(outcome.output.find(".full_drive.partial-"), std::string::npos) << outcome.output;  // names the file
        expectNothingLeft("full_drive");

        ASSERT_TRUE(writeDriveAndDataset(scratch.dir, 12));
        outcome = runTravWithFileSizeLimit({"bev", "--drive", at("drive"), "--out", at("full_bev")}, 20 * 1024);
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        expectNothingLeft("full_bev");
        std::ofstream(at("tiny.yaml"))
            << tinyConfig("{epochs: 1, batch_size: 2, learning_rate: 1.0e-3, max_steps_per_epoch: 1, seed: 3}");
        outcome = runTravWithFileSizeLimit({"train", "--data", at("data"), "--config", at("tiny.yaml"), "--out",
                                            at("full_model")}, 8 * 1024);
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_NE(outcome.output.find("cannot write"), std::string::npos) << outcome.output;
        expectNothingLeft("full_model");
        outcome = test::runTrav("train --data " + at("data") + " --config " + at("tiny.yaml") + " --out " + at("model"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        outcome = runTravWithFileSizeLimit({"run", "--drive", at("drive"), "--model", at("model"), "--out", at("full_run")},
                                           2 * 1024);
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        expectNothingLeft("full_run");
        outcome = test::runTrav("run --drive " + at("drive") + " --model " + at("model") + " --out " + at("run"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        outcome = runTravWithFileSizeLimit({"eval", "--drive", at("drive"), "--pred", at("run")}, 1024);
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_FALSE(fs::exists(scratch.dir / "run" / "eval")) << "no half-written evaluation";
    }

    TEST(DistributedCli, TrainsResumesAndRunsAsAJobOfTwoLocalRanks)
    {
        const Scratch scratch;
        const auto path = [&](const std::string &name) { return (scratch.dir / name).string(); };
        ASSERT_TRUE(writeDriveAndDataset(scratch.dir, 12));
        std::ofstream(path("tiny.yaml"))
            << tinyConfig("{epochs: 1, batch_size: 2, learning_rate: 1.0e-3, max_steps_per_epoch: 3, seed: 3}");
        // The same training as a data-parallel job of 2 local ranks (Gloo over loopback), resumed for a second
        // epoch the same way; trav run loads its model like any other.
        test::CliOutcome outcome = test::runTrav("train --nproc 2 --data " + path("data") + " --config " + path("tiny.yaml") + " --out " +
                             path("model_ddp"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        EXPECT_NE(outcome.output.find("rank 0 of 2"), std::string::npos) << outcome.output;
        EXPECT_NE(outcome.output.find("rank 1 of 2"), std::string::npos) << outcome.output;
        std::ofstream(path("tiny2.yaml"))
            << tinyConfig("{epochs: 2, batch_size: 2, learning_rate: 1.0e-3, max_steps_per_epoch: 3, seed: 3}");
        outcome = test::runTrav("train --nproc 2 --resume --data " + path("data") + " --config " + path("tiny2.yaml") +
                             " --out " + path("model_ddp"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        EXPECT_NE(outcome.output.find("trained 2 epochs"), std::string::npos) << outcome.output;
        outcome = test::runTrav("run --drive " + path("drive") + " --model " + path("model_ddp") + " --out " +
                             path("adaptive_ddp"));
        ASSERT_EQ(outcome.exit_code, 0) << outcome.output;
        outcome = test::runTrav("train --nproc 2 --backend nccl --data " + path("data") + " --config " + path("tiny.yaml") +
                             " --out " + path("model_nccl"));  // CPU tensors: Gloo's, not NCCL's
        EXPECT_EQ(outcome.exit_code, 2) << outcome.output;
        EXPECT_NE(outcome.output.find("nccl"), std::string::npos) << outcome.output;
        EXPECT_FALSE(fs::exists(scratch.dir / "model_nccl"));
    }

    TEST(Interruption, SigtermToADataParallelTrainingStopsEveryRank)
    {
        const Scratch scratch;
        const auto at = [&](const std::string &name) { return (scratch.dir / name).string(); };
        ASSERT_TRUE(writeDriveAndDataset(scratch.dir, 8));
        std::ofstream(at("long.yaml")) << tinyConfig("{epochs: 100000, batch_size: 1, learning_rate: 1.0e-3, seed: 3}");
        const fs::path out = scratch.dir / "model";
        const pid_t launcher = startTrav({"train", "--nproc", "2", "--data", at("data"), "--config", at("long.yaml"),
                                          "--out", out.string()});
        // The ranks are the launcher's children; rank 0 stages --out under its own pid: wait for its checkpoint.
        fs::path staging;
        ASSERT_TRUE(waitFor(
            [&] {
                for (const auto &entry : fs::directory_iterator(scratch.dir))
                    if (entry.path().filename().string().rfind(".model.partial-", 0) == 0 &&
                        fs::exists(entry.path() / "training.yaml"))
                    {
                        staging = entry.path();
                        return true;
                    }
                return false;
            },
            120.0));
        std::this_thread::sleep_for(std::chrono::milliseconds(500));  // a few steps
        ::kill(launcher, SIGTERM);
        EXPECT_EQ(exitCodeWithin(launcher, 60.0), 130);
        EXPECT_FALSE(fs::exists(out));
        EXPECT_TRUE(waitFor([&] { return !fs::exists(staging); }, 20.0)) << staging << " stayed";
    }
}  // namespace trav
