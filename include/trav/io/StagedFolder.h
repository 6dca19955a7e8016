#pragma once
/// \file
/// \brief Output folders written all or nothing: the work goes into a hidden sibling of the target, which is
/// renamed onto the target only when complete, so that a failed, interrupted or killed command never leaves a
/// half-written folder under the name a later step reads.

#include <string>

namespace trav::io
{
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
        /// \brief Renames the staging folder onto the target. \throws InputError naming the target when it
        /// cannot (the staging folder is then removed).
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
