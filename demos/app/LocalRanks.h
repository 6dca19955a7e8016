#pragma once
/// \file
/// \brief Starts the ranks of a one-machine distributed job as child processes, the way `torchrun --standalone
/// --nproc-per-node N` does: each child is this program with `arguments` and torchrun's environment (WORLD_SIZE,
/// RANK, LOCAL_RANK, LOCAL_WORLD_SIZE, MASTER_ADDR=127.0.0.1, MASTER_PORT).

#include <string>
#include <vector>

namespace trav::app
{
    struct LocalRanksOptions
    {
        int processes = 2;        ///< ranks to start (>= 2)
        int master_port = 0;      ///< rank 0's rendezvous port; 0: a free one, picked now
        double grace_s = 10.0;    ///< after a rank fails, the others get SIGTERM, then SIGKILL after this [s]
    };

    /// \brief Runs `arguments` (without the program name) as `options.processes` ranks; returns 0 when every rank
    /// succeeded, else the first failing rank's exit code (128 + signal when one was killed), after stopping the
    /// others. SIGINT / SIGTERM to this process stop every rank (kExitInterrupted). \throws InputError when the
    /// ranks cannot be started.
    int runLocalRanks(const std::vector<std::string> &arguments, const LocalRanksOptions &options);
}  // namespace trav::app
