#pragma once
/// \file
/// \brief Private: the closed-set index of HybridAStar, mapping a lattice cell (x cell, y cell, heading
/// bin) to the node that occupies it.

#include "KeyHash.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace trav::planners::detail
{
    /// \brief Maps lattice cells to node indices. A flat array when the lattice is small enough (the
    /// usual case: a 300 x 300 x 72 lattice is 26 MB), an open-addressing hash table otherwise. clear() costs
    /// O(cells touched by the last search), never O(lattice).
    class LatticeIndex
    {
    public:
        /// \brief Lattices of at most this many cells use the flat array (64 MiB of int32).
        static constexpr std::int64_t kMaxDenseCells = std::int64_t{1} << 24;

        /// \brief Prepares for a lattice of `cell_count` cells and forgets everything.
        void configure(std::int64_t cell_count);
        /// \brief The node in `cell`, or -1.
        int find(std::int64_t cell) const
        {
            if (dense_mode_)
                return dense_[static_cast<std::size_t>(cell)];
            return findHashed(cell);
        }
        /// \brief Records that `node` occupies `cell` (which must be free).
        void insert(std::int64_t cell, int node);
        /// \brief Forgets all entries.
        void clear();
        bool denseMode() const
        {
            return dense_mode_;
        }

    private:
        struct Slot
        {
            std::int64_t key = -1;
            int value = -1;
        };

        int findHashed(std::int64_t cell) const;
        void growHash();
        static std::size_t hash(std::int64_t key)
        {
            return mixKey(static_cast<std::uint64_t>(key));
        }

        bool dense_mode_ = true;
        std::vector<int> dense_;
        std::vector<std::int64_t> touched_;
        std::vector<Slot> table_;
        std::size_t hashed_count_ = 0;
    };
}  // namespace trav::planners::detail
