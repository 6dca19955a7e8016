#pragma once
/// \file
/// \brief Atomic file writes, the one implementation trav has (private, header only: trav::io's public
/// writeFileAtomically() / writeFilesAtomically() and trav::learning, also when it builds alone, use it). Each file
/// goes to a fresh temporary in its own folder (created exclusively; its name keeps the extension, so writers that
/// pick the format by extension work), is flushed to disk, and only when every file of the group is written are
/// they renamed over their targets, in the order given. A failure removes the temporaries and leaves the targets
/// untouched.

#include "trav/core/Error.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace trav::common
{
    /// \brief One file of a group: its final path, and what writes its content to the temporary path it is given.
    struct AtomicFile
    {
        std::string path;
        std::function<void(const std::string &temp_path)> writer;
    };

    namespace atomic_detail
    {
        namespace fs = std::filesystem;

        inline std::string systemError(int error_number)
        {
            return std::strerror(error_number);
        }

        inline std::string folderOf(const fs::path &target)
        {
            const fs::path parent = target.parent_path();
            return parent.empty() ? std::string(".") : parent.string();
        }

        /// A fresh name in the target's folder: ".<name>.tmp<random><extension>".
        inline std::string temporaryNameFor(const fs::path &target, std::mt19937 &random)
        {
            std::ostringstream name;
            name << '.' << target.filename().string() << ".tmp" << std::hex << random() << target.extension().string();
            return (fs::path(folderOf(target)) / name.str()).string();
        }

        /// Creates an empty temporary file next to the target (exclusively, so that two writers never share one)
        /// and returns its path.
        inline std::string createTemporaryFile(const std::string &target)
        {
            std::random_device seed;
            std::mt19937 random(seed());
            constexpr int kAttempts = 64;
            for (int attempt = 0; attempt < kAttempts; ++attempt)
            {
                const std::string temp = temporaryNameFor(fs::path(target), random);
                const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
                if (fd >= 0)
                {
                    ::close(fd);
                    return temp;
                }
                if (errno != EEXIST)
                    throw InputError("cannot write '" + target + "': cannot create a file in folder '" +
                                     folderOf(fs::path(target)) + "': " + systemError(errno));
            }
            throw InputError("cannot write '" + target + "': no free temporary file name in its folder");
        }

        /// Flushes a written temporary to disk, so that the rename never exposes an empty file.
        inline void syncToDisk(const std::string &temp, const std::string &target)
        {
            const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
            if (fd < 0)
                throw InputError("cannot write '" + target + "': its temporary file '" + temp +
                                 "' disappeared: " + systemError(errno));
            const int synced = ::fsync(fd);
            const int sync_error = errno;
            ::close(fd);
            if (synced != 0)
                throw InputError("cannot write '" + target + "': " + systemError(sync_error));
        }

        /// Removes the temporary files of a group unless they were committed (renamed).
        class TemporaryFiles
        {
        public:
            TemporaryFiles() = default;
            TemporaryFiles(const TemporaryFiles &) = delete;
            TemporaryFiles &operator=(const TemporaryFiles &) = delete;
            ~TemporaryFiles()
            {
                for (const std::string &temp : paths_)
                    if (!temp.empty())
                        std::remove(temp.c_str());
            }
            void add(const std::string &temp)
            {
                paths_.push_back(temp);
            }
            const std::string &at(std::size_t index) const
            {
                return paths_[index];
            }
            void committed(std::size_t index)
            {
                paths_[index].clear();
            }

        private:
            std::vector<std::string> paths_;
        };

        /// Refuses targets that are folders before anything is written (a rename onto them would fail half-way
        /// through a group).
        inline void requireNotFolder(const std::string &target)
        {
            std::error_code error;
            if (fs::is_directory(target, error))
                throw InputError("cannot write '" + target + "': a folder of that name exists");
        }

        inline void renameOver(const std::string &temp, const std::string &target)
        {
            if (std::rename(temp.c_str(), target.c_str()) != 0)
                throw InputError("cannot write '" + target + "': rename from its temporary file failed: " +
                                 systemError(errno));
        }
    }  // namespace atomic_detail

    /// \brief Writes the files as one unit (see the file comment). If a target is an existing folder, nothing is
    /// written. If a rename fails nevertheless (renames within one folder practically never do), the remaining
    /// temporaries are removed and the error propagates; files renamed before it stay renamed.
    /// \throws InputError naming the path that failed; whatever a writer throws.
    inline void writeFilesAtomically(const std::vector<AtomicFile> &files)
    {
        using namespace atomic_detail;
        for (const AtomicFile &file : files)
            requireNotFolder(file.path);
        TemporaryFiles temps;
        for (std::size_t i = 0; i < files.size(); ++i)
        {
            temps.add(createTemporaryFile(files[i].path));
            files[i].writer(temps.at(i));
            syncToDisk(temps.at(i), files[i].path);
        }
        for (std::size_t i = 0; i < files.size(); ++i)
        {
            renameOver(temps.at(i), files[i].path);
            temps.committed(i);
        }
    }

    /// \brief writeFilesAtomically() of one file.
    inline void writeFileAtomically(const std::string &path, const std::function<void(const std::string &)> &writer)
    {
        writeFilesAtomically({AtomicFile{path, writer}});
    }
}  // namespace trav::common
