#pragma once
/// \file
/// \brief Small pieces every trav command uses: parsing of number lists, exit codes, progress bars.

#include "trav/curves/PlanarCurve.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace trav::app
{
    /// \brief Exit codes of the trav commands.
    enum ExitCode : int
    {
        kExitSuccess = 0,
        kExitNoSolution = 1,  ///< the command ran but did not reach its goal (e.g. no path found)
        kExitBadInput = 2,    ///< bad input: a missing / malformed file, a bad value; nothing written
        kExitInterrupted = 130  ///< SIGINT / SIGTERM: the partial output was removed (128 + SIGINT, as shells do)
    };

    /// \brief Thrown where a command notices SIGINT / SIGTERM (ProgressBar::advance(), throwIfInterrupted()): its
    /// destructors remove the partial output, main() exits with kExitInterrupted.
    struct Interrupted : std::runtime_error
    {
        explicit Interrupted(int signal_number);
        int signal_number;
    };

    /// \brief Makes SIGINT and SIGTERM set a flag that throwIfInterrupted() turns into Interrupted. A second signal
    /// ends the process at once, and so does the first one's 10 s alarm (exit 130) where the work reaches no progress
    /// step in time (a planner's solve): then the hidden staging folder stays, for the next run to remove. The flag
    /// is the process's only global mutable state: a signal handler can do nothing else safely.
    void installInterruptHandlers();
    /// \brief \throws Interrupted when a SIGINT or SIGTERM arrived since installInterruptHandlers().
    void throwIfInterrupted();

    /// \brief Parses "a,b,c" into exactly `count` finite numbers. \throws InputError naming `what`.
    std::vector<double> parseNumberList(const std::string &text, std::size_t count, const std::string &what);
    /// \brief Parses "x,y,yaw" ([m], [m], [rad]). \throws InputError naming `what`.
    curves::Pose2D parsePose(const std::string &text, const std::string &what);

    /// \brief The names trav::planners::makePlanner() knows, comma-separated.
    std::string joinedPlannerNames();
    /// \brief \throws InputError listing the known planners when `name` is not one of them.
    void requireKnownPlanner(const std::string &name);

    /// \brief The most LibTorch CPU threads a command accepts: a limit before work (100,000 hung `trav run`).
    inline constexpr int kMaxThreads = 1024;
    /// \brief Empty when `threads` lies in [0, kMaxThreads] (0: LibTorch's default), else what is wrong.
    std::string threadsProblem(int threads);

    /// \brief \throws InputError naming `what` and `folder` unless it is a prediction folder that can be read:
    /// trav's own (with run.json) must hold io::kCompletionMarker; another tool's (no run.json) is read as it is.
    void requireCompletePredictions(const std::string &folder, const std::string &what);

    /// \brief Creates a folder (and its parents). \throws InputError when that fails.
    void createDirectories(const std::string &path);
    /// \brief \throws InputError naming `path` when it exists and is not an empty folder (commands never write into
    /// an earlier run's output).
    void requireEmptyOrAbsent(const std::string &path);

    /// \brief A one-line progress bar on stderr: count, percentage, rate and ETA. Silent when stderr is
    /// not a terminal, except for a final summary line.
    class ProgressBar
    {
    public:
        ProgressBar(std::string label, std::size_t total);
        ~ProgressBar();
        ProgressBar(const ProgressBar &) = delete;
        ProgressBar &operator=(const ProgressBar &) = delete;

        /// \brief Advances by `steps`, with an optional note shown after the bar. \throws Interrupted after a SIGINT
        /// or SIGTERM (throwIfInterrupted()): long work stops at its next step.
        void advance(std::size_t steps = 1, const std::string &note = {});
        void finish();

    private:
        void draw(bool final_line);

        std::string label_;
        std::size_t total_;
        std::size_t done_ = 0;
        std::string note_;
        bool interactive_;
        bool finished_ = false;
        std::chrono::steady_clock::time_point start_;
        std::chrono::steady_clock::time_point last_draw_;
    };
}  // namespace trav::app
