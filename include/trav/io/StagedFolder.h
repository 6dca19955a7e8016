#pragma once
/// \file
/// \brief Output folders written all or nothing: the work goes into a hidden sibling of the target, which is
/// renamed onto the target only when complete, so that a failed, interrupted or killed command never leaves a
/// half-written folder under the name a later step reads.

#include <string>

namespace trav::io
{
    /// \brief The file StagedFolder::commit() writes into every folder it completes. Commands that read trav's
    /// own outputs (datasets, models, prediction folders) require it: a folder without it was written by an
    /// interrupted command, an older trav, or by hand.
    inline constexpr const char *kCompletionMarker = "trav.complete";

    /// \brief Writes the completion marker into \p folder (atomically): for a folder completed in place, as
    /// `trav train --resume` does. \throws InputError naming the folder when it cannot.
    void markComplete(const std::string &folder);

    /// \brief Removes the completion marker of \p folder before it is changed in place.
    void markIncomplete(const std::string &folder);

    /// \brief Throws InputError naming \p what and \p folder unless \p folder is a folder that holds the
    /// completion marker.
    void requireCompleteFolder(const std::string &folder, const std::string &what);

    /// \brief A folder written all or nothing.
    ///
    /// The constructor checks the target (absent, an empty folder, or with `replace_existing` any folder) and
    /// creates the staging folder `<parent>/.<name>.partial-<pid>` beside it (same file system, so the rename is
    /// atomic). Writers write into path(); commit() renames it onto target() (an empty target folder is removed
    /// first; with `replace_existing` an existing one is moved aside, then removed). Destroyed without commit()
    /// (an exception, an interruption the caller turned into one), the staging folder and everything in it is
    /// removed. After `kill -9` the hidden staging folder stays behind, never the target: a later StagedFolder
    /// of the same target removes staging folders whose process is gone.
    class StagedFolder
    {
    public:
        /// \throws InputError naming the target when it is a file, a non-empty folder (unless
        /// `replace_existing`), or when its parent cannot be created or written.
        explicit StagedFolder(std::string target, bool replace_existing = false);
        ~StagedFolder();
        StagedFolder(const StagedFolder &) = delete;
        StagedFolder &operator=(const StagedFolder &) = delete;

        /// \brief Where to write (the staging folder; exists and is empty at first).
        const std::string &path() const
        {
            return staging_;
        }
        /// \brief Where the folder ends up.
        const std::string &target() const
        {
            return target_;
        }
        /// \brief Writes the completion marker into the staging folder and renames it onto the target.
        /// \throws InputError naming the target when it cannot (the staging folder is then removed).
        void commit();
        bool committed() const
        {
            return committed_;
        }

    private:
        std::string target_;
        std::string staging_;
        bool replace_existing_ = false;
        bool committed_ = false;
    };
}  // namespace trav::io
