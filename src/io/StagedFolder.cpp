#include "trav/io/StagedFolder.h"

#include "trav/core/Error.h"
#include "trav/io/AtomicFile.h"

#include <cerrno>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace trav::io
{
    namespace fs = std::filesystem;

    namespace
    {
        constexpr const char *kPartialTag = ".partial-";

        /// `<parent>/.<name>.partial-` (the prefix of every staging folder of `target`).
        fs::path stagingPrefix(const fs::path &target)
        {
            return target.parent_path() / ("." + target.filename().string() + kPartialTag);
        }

        /// Removes staging folders of `target` left by processes that no longer exist (kill -9, power loss).
        void removeAbandonedStaging(const fs::path &target)
        {
            const std::string prefix = stagingPrefix(target).filename().string();
            std::error_code error;
            for (fs::directory_iterator it(target.parent_path(), error), end; !error && it != end; it.increment(error))
            {
                const std::string name = it->path().filename().string();
                if (name.rfind(prefix, 0) != 0)
                    continue;
                const std::string pid_text = name.substr(prefix.size());
                if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos ||
                    pid_text.size() > 9)
                    continue;
                const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
                if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH)
                {
                    std::error_code ignored;
                    fs::remove_all(it->path(), ignored);
                }
            }
        }
    }  // namespace

    void markComplete(const std::string &folder)
    {
        writeTextFileAtomically((fs::path(folder) / kCompletionMarker).string(), "written completely by trav\n");
    }

    void markIncomplete(const std::string &folder)
    {
        std::error_code error;
        fs::remove(fs::path(folder) / kCompletionMarker, error);
        if (error)
            throw InputError(folder + ": cannot remove its completion marker " + kCompletionMarker + ": " +
                             error.message());
    }

    void requireCompleteFolder(const std::string &folder, const std::string &what)
    {
        std::error_code error;
        if (!fs::exists(folder, error))
            throw InputError(what + " '" + folder + "': no such folder");
        if (!fs::is_directory(folder, error))
            throw InputError(what + " '" + folder + "': not a folder");
        if (!fs::is_regular_file(fs::path(folder) / kCompletionMarker, error))
            throw InputError(what + " '" + folder + "': incomplete: it holds no " + kCompletionMarker +
                             " (the command that wrote it was interrupted, or it was made by an older trav or by "
                             "hand; write it again)");
    }

    StagedFolder::StagedFolder(std::string target, bool replace_existing)
      : target_(std::move(target)), replace_existing_(replace_existing)
    {
        if (target_.empty())
            throw InputError("output folder: empty path");
        fs::path target_path = fs::path(target_).lexically_normal();
        if (target_path.filename().empty())  // "out/" -> "out"
            target_path = target_path.parent_path();
        if (target_path.parent_path().empty())
            target_path = fs::path(".") / target_path;
        std::error_code error;
        if (fs::exists(target_path, error))
        {
            if (!fs::is_directory(target_path, error))
                throw InputError(target_ + ": output folder is a file (choose another)");
            if (!replace_existing_ && !fs::is_empty(target_path, error))
                throw InputError(target_ + ": output folder exists and is not empty (choose another)");
        }
        fs::create_directories(target_path.parent_path(), error);
        if (error)
            throw InputError("cannot create the folder of '" + target_ + "': " + error.message());
        removeAbandonedStaging(target_path);
        const fs::path staging = fs::path(stagingPrefix(target_path).string() + std::to_string(::getpid()));
        fs::remove_all(staging, error);  // an earlier StagedFolder of this process and target, never committed
        if (!fs::create_directory(staging, error) || error)
            throw InputError("cannot create the output folder '" + target_ + "' (staging " + staging.string() +
                             "): " + (error ? error.message() : std::string("it already exists")));
        target_ = target_path.string();
        staging_ = staging.string();
    }

    StagedFolder::~StagedFolder()
    {
        if (committed_)
            return;
        std::error_code ignored;
        fs::remove_all(staging_, ignored);
    }

    void StagedFolder::commit()
    {
        if (committed_)
            return;
        markComplete(staging_);
        std::error_code error;
        fs::path aside;
        if (fs::exists(target_, error))
        {
            if (fs::is_directory(target_, error) && fs::is_empty(target_, error))
                fs::remove(target_, error);
            else if (replace_existing_)
            {
                aside = staging_ + ".old";
                fs::remove_all(aside, error);
                fs::rename(target_, aside, error);
            }
            else
                error = std::make_error_code(std::errc::directory_not_empty);
            if (error)
            {
                fs::remove_all(staging_, error);
                throw InputError(target_ + ": cannot replace the output folder: " + error.message());
            }
        }
        fs::rename(staging_, target_, error);
        if (error)
        {
            const std::string message = error.message();
            if (!aside.empty())
                fs::rename(aside, target_, error);  // put the old folder back
            fs::remove_all(staging_, error);
            throw InputError(target_ + ": cannot create the output folder: " + message);
        }
        committed_ = true;
        if (!aside.empty())
            fs::remove_all(aside, error);
    }
}  // namespace trav::io
