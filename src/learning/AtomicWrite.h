#pragma once
/// \file
/// \brief Private: atomic file writes for trav::learning (temporary file in the target's folder + rename),
/// the same contract as trav::io::writeFileAtomically (include/trav/io/AtomicFile.h), re-implemented here
/// because trav::learning builds without trav::io.

#include "trav/core/Error.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace trav::learning
{
    /// \brief Calls `writer(temp_path)` (a temporary beside `path`, keeping its extension), then renames it
    /// over `path`. On any failure the temporary is removed and `path` is untouched.
    /// \throws InputError naming the path; whatever the writer throws.
    inline void writeAtomically(const std::string &path, const std::function<void(const std::string &)> &writer)
    {
        namespace fs = std::filesystem;
        const fs::path target(path);
        const fs::path temp = target.parent_path() /
                              (".tmp-" + std::to_string(::getpid()) + "-" + target.filename().string());
        try
        {
            writer(temp.string());
            std::error_code error;
            fs::rename(temp, target, error);
            if (error)
                throw InputError(path + ": cannot write (rename failed: " + error.message() + ")");
        }
        catch (...)
        {
            std::error_code ignored;
            fs::remove(temp, ignored);
            throw;
        }
    }

    /// \brief What `serialise(stream)` writes, in memory. LibTorch's archive writer must never write a file itself:
    /// when a write fails (a full disk) its destructor throws during the unwinding and the process aborts
    /// (LibTorch 1.13, PyTorchStreamWriter), so trav serialises to memory and writes the file with checked I/O.
    /// \throws InputError naming `what` when serialising fails.
    template <typename Serialise>
    std::string serialisedBytes(Serialise serialise, const std::string &what = "weights")
    {
        std::ostringstream bytes(std::ios::binary);
        try
        {
            serialise(bytes);
        }
        catch (const std::exception &e)
        {
            throw InputError(what + ": cannot serialise (" + e.what() + ")");
        }
        return bytes.str();
    }

    /// \brief writeAtomically() of a text.
    inline void writeTextAtomically(const std::string &path, const std::string &text)
    {
        writeAtomically(path, [&](const std::string &temp) {
            std::ofstream out(temp, std::ios::binary | std::ios::trunc);
            out << text;
            out.flush();
            if (!out)
                throw InputError(path + ": cannot write (" + std::strerror(errno) + ")");
        });
    }
}  // namespace trav::learning
