#include "LatticeIndex.h"

#include <algorithm>

namespace trav::planners::detail
{
    void LatticeIndex::configure(std::int64_t cell_count)
    {
        const bool dense = cell_count <= kMaxDenseCells;
        if (dense && dense_mode_ && static_cast<std::int64_t>(dense_.size()) == cell_count)
        {
            clear();  // same lattice: only the touched entries need resetting
            return;
        }
        dense_mode_ = dense;
        touched_.clear();
        table_.clear();
        hashed_count_ = 0;
        if (dense_mode_)
        {
            dense_.assign(static_cast<std::size_t>(std::max<std::int64_t>(cell_count, 0)), -1);
        }
        else
        {
            std::vector<int>().swap(dense_);
            table_.assign(std::size_t{1} << 16U, Slot{});
        }
    }

    void LatticeIndex::insert(std::int64_t cell, int node)
    {
        if (dense_mode_)
        {
            dense_[static_cast<std::size_t>(cell)] = node;
            touched_.push_back(cell);
            return;
        }
        if (2 * (hashed_count_ + 1) > table_.size())
            growHash();
        const std::size_t mask = table_.size() - 1;
        for (std::size_t i = hash(cell) & mask;; i = (i + 1) & mask)
        {
            if (table_[i].key < 0)
            {
                table_[i] = {cell, node};
                ++hashed_count_;
                return;
            }
            if (table_[i].key == cell)
            {
                table_[i].value = node;
                return;
            }
        }
    }

    int LatticeIndex::findHashed(std::int64_t cell) const
    {
        const std::size_t mask = table_.size() - 1;
        for (std::size_t i = hash(cell) & mask;; i = (i + 1) & mask)
        {
            if (table_[i].key < 0)
                return -1;
            if (table_[i].key == cell)
                return table_[i].value;
        }
    }

    void LatticeIndex::growHash()
    {
        std::vector<Slot> old;
        old.swap(table_);
        table_.assign(std::max<std::size_t>(old.size() * 2, std::size_t{1} << 16U), Slot{});
        hashed_count_ = 0;
        for (const Slot &slot : old)
            if (slot.key >= 0)
                insert(slot.key, slot.value);
    }

    void LatticeIndex::clear()
    {
        if (dense_mode_)
        {
            for (const std::int64_t cell : touched_)
                dense_[static_cast<std::size_t>(cell)] = -1;
            touched_.clear();
        }
        else
        {
            std::fill(table_.begin(), table_.end(), Slot{});
            hashed_count_ = 0;
        }
    }
}  // namespace trav::planners::detail
