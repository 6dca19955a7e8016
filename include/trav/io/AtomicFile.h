#pragma once
/// \file
/// \brief Atomic file writes: write to a temporary file in the target's folder, then rename it over the
/// target, so that readers never see a half-written file and a failed write leaves the target untouched.

#include <functional>
#include <string>
#include <vector>

namespace trav::io
{
    /// \brief Writes one file's content to the path it is given (a temporary file).
    using FileWriter = std::function<void(const std::string &temp_path)>;

    /// \brief One file of a group written together by writeFilesAtomically().
    struct PendingFile
    {
        std::string path;   ///< the final path of the file
        FileWriter writer;  ///< writes the content to the temporary path it is given
    };

    /// \brief Writes `path` atomically: creates an empty temporary file in the same folder (its name keeps
    /// the target's extension, so that writers that pick the format by extension, like OpenCV's
    /// imwrite, work), calls `writer` with its path, flushes it to disk and renames it over `path`.
    ///
    /// If the writer throws, or the temporary cannot be created or renamed, the temporary is removed,
    /// `path` is left as it was, and the error propagates.
    /// \throws InputError naming the path when the folder does not exist or is not writable, the path is
    /// a folder, or the rename fails; whatever the writer throws.
    void writeFileAtomically(const std::string &path, const FileWriter &writer);

    /// \brief Writes several files as one unit: every file goes to its temporary first (in the order
    /// given); only when all of them were written are they renamed onto their paths, in the order given
    /// (put the file that names the others, e.g. a map's YAML, last).
    ///
    /// If a target is an existing folder, nothing is written. If any writer throws, all temporaries are
    /// removed and no target is touched. If a rename fails nevertheless (renames within one folder
    /// practically never do), the remaining temporaries are removed and the error propagates; files
    /// renamed before it stay renamed.
    /// \throws InputError naming the path that failed; whatever a writer throws.
    void writeFilesAtomically(const std::vector<PendingFile> &files);

    /// \brief Writes a text file atomically (see writeFileAtomically()).
    /// \throws InputError naming the path when it cannot be written.
    void writeTextFileAtomically(const std::string &path, const std::string &text);
}  // namespace trav::io
