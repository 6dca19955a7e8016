#pragma once
/// \file
/// \brief Private: trav::learning's file writes: src/common/AtomicFiles.h (trav::learning builds without
/// trav::io, so it includes the header-only writer io's is made of), and serialisation to memory first.

#include "../common/AtomicFiles.h"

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
    /// \brief Calls `writer(temp_path)` (a temporary beside `path`, keeping its extension), flushes it to disk and
    /// renames it over `path` (src/common/AtomicFiles.h, trav's one atomic writer). On any failure the temporary
    /// is removed and `path` is untouched.
    /// \throws InputError naming the path; whatever the writer throws.
    inline void writeAtomically(const std::string &path, const std::function<void(const std::string &)> &writer)
    {
        common::writeFileAtomically(path, writer);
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
