#pragma once
/// \file
/// \brief A process-wide allocator setting for programs that run the network every frame, and what the heap
/// holds (to tell memory in use from memory kept for reuse).

#include <optional>

namespace trav::online
{
    /// \brief Keeps freed memory in the heap for reuse instead of handing it back to the operating system.
    ///
    /// Every inference allocates and frees activation buffers of ~10-25 MB. glibc serves such blocks with
    /// mmap and returns them (munmap, heap trimming), so the next frame page-faults them in again: on the
    /// 2-core VM of docs/BENCHMARKS.md that made the inference p95 2-3x its median (cpu.yaml's network: p50
    /// 33 ms, p95 77-97 ms; with this setting p95 33-40 ms). This sets glibc's mmap threshold to its maximum
    /// (32 MiB: larger blocks are still mapped) and its trim threshold to 1 GiB, i.e. the heap keeps up to
    /// 1 GiB of freed memory; memory use stays flat when every frame allocates the same.
    ///
    /// It changes the whole process (like at::set_num_threads), so the application calls it once at start-up
    /// (`trav` does, as does demos/examples/embed_live_layer.cpp); the library never does on its own.
    /// \return true when applied, false where the C library is not glibc or a sanitizer's allocator replaces it
    /// (nothing changed).
    bool keepFreedMemoryForReuse();

    /// \brief What the C library's heap holds [MiB]: blocks in use, and free memory it keeps mapped.
    struct HeapUsage
    {
        double in_use_mib = 0.0;    ///< allocated and not freed, every arena and mmap'ed block [MiB]
        double kept_free_mib = 0.0; ///< freed, still mapped by the heap (resident where touched before) [MiB]
    };

    /// \brief The heap's usage now (glibc's mallinfo2, every thread's arena), or std::nullopt where the C library
    /// is not glibc or a sanitizer's allocator replaces it. Takes the allocator's locks and walks every free chunk
    /// (4.7 ms with 10^5 free chunks on the VM of docs/BENCHMARKS.md): sample it, not on every frame.
    std::optional<HeapUsage> heapUsage();
}  // namespace trav::online
