#pragma once
// Runs the trav command line (TRAV_CLI, the binary's path, defined by the test's CMake) and captures what it
// says and its exit code.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace trav::test
{
    struct CliOutcome
    {
        int exit_code = -1;
        std::string output;  // stdout + stderr
    };

    inline CliOutcome runTrav(const std::string &arguments)
    {
        const std::string command = std::string(TRAV_CLI) + " " + arguments + " 2>&1";
        CliOutcome outcome;
        FILE *pipe = popen(command.c_str(), "r");
        if (pipe == nullptr)
            return outcome;
        char buffer[4096];
        while (std::fgets(buffer, sizeof buffer, pipe) != nullptr)
            outcome.output += buffer;
        const int status = pclose(pipe);
        outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return outcome;
    }
}  // namespace trav::test
