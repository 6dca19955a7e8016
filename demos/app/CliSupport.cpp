#include "CliSupport.h"

#include "trav/core/Error.h"
#include "trav/io/StagedFolder.h"
#include "trav/planners/PlannerRegistry.h"

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <sstream>

namespace trav::app
{
    std::vector<double> parseNumberList(const std::string &text, std::size_t count, const std::string &what)
    {
        std::vector<double> values;
        std::stringstream stream(text);
        std::string item;
        while (std::getline(stream, item, ','))
        {
            std::size_t used = 0;
            double value = 0.0;
            try
            {
                value = std::stod(item, &used);
            }
            catch (const std::exception &)
            {
                used = 0;
            }
            if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(value))
                throw InputError(what + ": '" + item + "' in '" + text + "' is not a finite number");
            values.push_back(value);
        }
        if (values.size() != count)
        {
            std::ostringstream why;
            why << what << ": expected " << count << " comma-separated numbers, got '" << text << "'";
            throw InputError(why.str());
        }
        return values;
    }

    curves::Pose2D parsePose(const std::string &text, const std::string &what)
    {
        const std::vector<double> v = parseNumberList(text, 3, what + " (x,y,yaw in m, m, rad)");
        return {v[0], v[1], v[2]};
    }

    std::string joinedPlannerNames()
    {
        std::string joined;
        for (const std::string &name : planners::plannerNames())
            joined += (joined.empty() ? "" : ", ") + name;
        return joined;
    }

    void requireKnownPlanner(const std::string &name)
    {
        for (const std::string &known : planners::plannerNames())
            if (known == name)
                return;
        throw InputError("unknown planner '" + name + "' (known: " + joinedPlannerNames() + ")");
    }

    std::string threadsProblem(int threads)
    {
        if (threads >= 0 && threads <= kMaxThreads)
            return "";
        return "threads: must be in [0, " + std::to_string(kMaxThreads) + "] (0: LibTorch's default), got " +
               std::to_string(threads);
    }

    void requireCompletePredictions(const std::string &folder, const std::string &what)
    {
        std::error_code error;
        if (std::filesystem::exists(std::filesystem::path(folder) / "run.json", error))
            io::requireCompleteFolder(folder, what);
    }

    void createDirectories(const std::string &path)
    {
        std::error_code error;
        std::filesystem::create_directories(path, error);
        if (error || !std::filesystem::is_directory(path))
            throw InputError("cannot create the output folder '" + path + "': " + error.message());
    }

    void requireEmptyOrAbsent(const std::string &path)
    {
        std::error_code error;
        if (std::filesystem::exists(path, error) &&
            !(std::filesystem::is_directory(path, error) && std::filesystem::is_empty(path, error)))
            throw InputError(path + ": output folder exists and is not empty (choose another)");
    }

    ProgressBar::ProgressBar(std::string label, std::size_t total)
      : label_(std::move(label))
      , total_(total)
      , interactive_(isatty(STDERR_FILENO) != 0)
      , start_(std::chrono::steady_clock::now())
      , last_draw_(start_)
    {
    }

    ProgressBar::~ProgressBar()
    {
        finish();
    }

    namespace
    {
        /// The signal that asked the process to stop, 0 while none did (see installInterruptHandlers()).
        volatile std::sig_atomic_t interrupt_signal = 0;

        /// Work that never reaches a progress step (a planner's solve, a stuck allocation) must still stop.
        constexpr unsigned kSecondsToStop = 10;

        extern "C" void exitInterrupted(int)
        {
            ::_exit(kExitInterrupted);  // async-signal-safe; an unfinished staging folder stays hidden
        }

        extern "C" void recordInterrupt(int signal_number)
        {
            interrupt_signal = signal_number;
            std::signal(signal_number, SIG_DFL);  // a second one ends the process
            std::signal(SIGALRM, exitInterrupted);
            ::alarm(kSecondsToStop);
        }
    }  // namespace

    Interrupted::Interrupted(int signal_number_)
      : std::runtime_error(std::string("interrupted by ") + (signal_number_ == SIGTERM ? "SIGTERM" : "SIGINT") +
                           ": the partial output was removed"),
        signal_number(signal_number_)
    {
    }

    void installInterruptHandlers()
    {
        std::signal(SIGINT, recordInterrupt);
        std::signal(SIGTERM, recordInterrupt);
    }

    void throwIfInterrupted()
    {
        if (interrupt_signal != 0)
            throw Interrupted(interrupt_signal);
    }

    void ProgressBar::advance(std::size_t steps, const std::string &note)
    {
        throwIfInterrupted();
        done_ += steps;
        note_ = note;
        const auto now = std::chrono::steady_clock::now();
        if (interactive_ && (now - last_draw_ > std::chrono::milliseconds(100) || done_ >= total_))
        {
            last_draw_ = now;
            draw(false);
        }
    }

    void ProgressBar::finish()
    {
        if (finished_)
            return;
        finished_ = true;
        draw(true);
    }

    void ProgressBar::draw(bool final_line)
    {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        const double fraction = total_ > 0 ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
        const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
        const double eta = rate > 0.0 ? static_cast<double>(total_ - std::min(done_, total_)) / rate : 0.0;
        constexpr int kWidth = 30;
        const int filled = static_cast<int>(std::round(fraction * kWidth));
        std::string bar(static_cast<std::size_t>(filled), '#');
        bar.resize(kWidth, '.');
        if (!interactive_ && !final_line)
            return;
        std::fprintf(stderr, "%s%s [%s] %zu/%zu %3.0f%% %.1f/s ETA %.0fs %s%s", interactive_ ? "\r" : "",
                     label_.c_str(), bar.c_str(), done_, total_, 100.0 * fraction, rate, eta, note_.c_str(),
                     final_line ? "\n" : "\033[K");
        std::fflush(stderr);
    }
}  // namespace trav::app
