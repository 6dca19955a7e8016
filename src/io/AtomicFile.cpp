#include "trav/io/AtomicFile.h"

#include "../common/AtomicFiles.h"
#include "ImageFiles.h"

namespace trav::io
{
    void writeFilesAtomically(const std::vector<PendingFile> &files)
    {
        std::vector<common::AtomicFile> group;
        group.reserve(files.size());
        for (const PendingFile &file : files)
            group.push_back({file.path, file.writer});
        common::writeFilesAtomically(group);
    }

    void writeFileAtomically(const std::string &path, const FileWriter &writer)
    {
        writeFilesAtomically({PendingFile{path, writer}});
    }

    void writeTextFileAtomically(const std::string &path, const std::string &text)
    {
        writeFileAtomically(path, [&](const std::string &temp) { detail::writeTextFile(temp, path, text); });
    }
}  // namespace trav::io
