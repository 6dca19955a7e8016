#pragma once
/// \file
/// \brief Private: a fixed-size array of zeros whose pages are mapped only when first written. Large arrays
/// are anonymous memory mappings of their own (POSIX mmap), so zeroing them costs nothing until used, also
/// when the allocator would recycle freed heap memory (a calloc from the heap must write every zero; glibc
/// serves blocks up to its dynamic mmap threshold from the heap). A search that touches a few thousand
/// entries of a 26 MB lattice pays for those pages, not for writing 26 MB at every new planner's setup.

#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/mman.h>
#define TRAV_ZEROED_ARRAY_MMAP 1
#endif

namespace trav::planners::detail
{
    template <typename T>
    class ZeroedArray
    {
        static_assert(std::is_trivially_copyable_v<T>, "ZeroedArray holds plain values whose zero bytes mean 0");

    public:
        /// \brief Arrays of at least this many bytes get a mapping of their own.
        static constexpr std::size_t kMapBytes = std::size_t{1} << 20;

        ZeroedArray() = default;
        /// \throws std::bad_alloc when the memory is not there.
        explicit ZeroedArray(std::size_t count) : size_(count)
        {
            if (count == 0)
                return;
            if (count > static_cast<std::size_t>(-1) / sizeof(T))
                throw std::bad_alloc();
            bytes_ = count * sizeof(T);
#ifdef TRAV_ZEROED_ARRAY_MMAP
            if (bytes_ >= kMapBytes)
            {
                void *p = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
                if (p == MAP_FAILED)
                    throw std::bad_alloc();
                data_ = static_cast<T *>(p);
                mapped_ = true;
                return;
            }
#endif
            data_ = static_cast<T *>(std::calloc(count, sizeof(T)));
            if (data_ == nullptr)
                throw std::bad_alloc();
        }
        ZeroedArray(const ZeroedArray &) = delete;
        ZeroedArray &operator=(const ZeroedArray &) = delete;
        ZeroedArray(ZeroedArray &&other) noexcept
        {
            swap(other);
        }
        ZeroedArray &operator=(ZeroedArray &&other) noexcept
        {
            ZeroedArray gone(std::move(other));
            swap(gone);
            return *this;
        }
        ~ZeroedArray()
        {
            release();
        }

        std::size_t size() const
        {
            return size_;
        }
        T &operator[](std::size_t i)
        {
            return data_[i];
        }
        const T &operator[](std::size_t i) const
        {
            return data_[i];
        }

    private:
        void swap(ZeroedArray &other) noexcept
        {
            std::swap(data_, other.data_);
            std::swap(size_, other.size_);
            std::swap(bytes_, other.bytes_);
            std::swap(mapped_, other.mapped_);
        }
        void release() noexcept
        {
            if (data_ == nullptr)
                return;
#ifdef TRAV_ZEROED_ARRAY_MMAP
            if (mapped_)
                munmap(data_, bytes_);
            else
#endif
                std::free(data_);
            data_ = nullptr;
        }

        T *data_ = nullptr;
        std::size_t size_ = 0;
        std::size_t bytes_ = 0;
        bool mapped_ = false;
    };
}  // namespace trav::planners::detail
