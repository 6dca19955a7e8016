#include "LocalRanks.h"

#include "CliSupport.h"

#include "trav/core/Error.h"
#include "trav/learning/DistributedTraining.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>

extern char **environ;

namespace trav::app
{
    namespace
    {
        int exitCodeOf(int status)
        {
            if (WIFEXITED(status))
                return WEXITSTATUS(status);
            if (WIFSIGNALED(status))
                return 128 + WTERMSIG(status);
            return 3;
        }

        /// Sends SIGTERM to the ranks still running, SIGKILL to those left after `grace_s`, and reaps them all.
        void stopRanks(std::vector<pid_t> &running, double grace_s)
        {
            for (const pid_t pid : running)
                ::kill(pid, SIGTERM);
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
            while (!running.empty())
            {
                int status = 0;
                const pid_t done = ::waitpid(-1, &status, WNOHANG);
                if (done > 0)
                    running.erase(std::remove(running.begin(), running.end(), done), running.end());
                else if (std::chrono::steady_clock::now() > deadline)
                {
                    for (const pid_t pid : running)
                        ::kill(pid, SIGKILL);
                    for (const pid_t pid : running)
                        ::waitpid(pid, &status, 0);
                    running.clear();
                }
                else
                    std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
        }
    }  // namespace

    int runLocalRanks(const std::vector<std::string> &arguments, const LocalRanksOptions &options)
    {
        if (options.processes < 2)
            throw InputError("--nproc " + std::to_string(options.processes) + ": must be >= 2");
        if (options.master_port < 0 || options.master_port > 65535)
            throw InputError("--master-port " + std::to_string(options.master_port) + ": must be in [0, 65535]");
        const int port = options.master_port > 0 ? options.master_port : learning::freeLoopbackPort();
        std::vector<std::string> base_environment;
        for (char **variable = environ; *variable != nullptr; ++variable)
        {
            const std::string entry = *variable;
            const std::string name = entry.substr(0, entry.find('='));
            if (name != "WORLD_SIZE" && name != "RANK" && name != "LOCAL_RANK" && name != "LOCAL_WORLD_SIZE" &&
                name != "MASTER_ADDR" && name != "MASTER_PORT")
                base_environment.push_back(entry);
        }
        std::vector<std::string> argv_strings{"trav"};
        argv_strings.insert(argv_strings.end(), arguments.begin(), arguments.end());
        std::vector<char *> argv;
        for (std::string &argument : argv_strings)
            argv.push_back(argument.data());
        argv.push_back(nullptr);

        std::vector<pid_t> running;
        for (int rank = 0; rank < options.processes; ++rank)
        {
            std::vector<std::string> environment = base_environment;
            const std::string world = std::to_string(options.processes);
            environment.push_back("WORLD_SIZE=" + world);
            environment.push_back("RANK=" + std::to_string(rank));
            environment.push_back("LOCAL_RANK=" + std::to_string(rank));
            environment.push_back("LOCAL_WORLD_SIZE=" + world);
            environment.push_back("MASTER_ADDR=127.0.0.1");
            environment.push_back("MASTER_PORT=" + std::to_string(port));
            std::vector<char *> envp;
            for (std::string &entry : environment)
                envp.push_back(entry.data());
            envp.push_back(nullptr);
            pid_t pid = 0;
            const int failed = ::posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), envp.data());
            if (failed != 0)
            {
                stopRanks(running, options.grace_s);
                throw InputError("--nproc: cannot start rank " + std::to_string(rank) + " (" + std::strerror(failed) + ")");
            }
            running.push_back(pid);
        }
        while (!running.empty())
        {
            int status = 0;
            const pid_t done = ::waitpid(-1, &status, WNOHANG);
            if (done > 0)
            {
                running.erase(std::remove(running.begin(), running.end(), done), running.end());
                const int code = exitCodeOf(status);
                if (code != 0)
                {
                    std::cerr << "trav train: a rank (pid " << done << ") exited with " << code
                              << "; stopping the others\n";
                    stopRanks(running, options.grace_s);
                    return code;
                }
                continue;
            }
            try
            {
                throwIfInterrupted();
            }
            catch (const Interrupted &)
            {
                stopRanks(running, options.grace_s);
                throw;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        return kExitSuccess;
    }
}  // namespace trav::app
