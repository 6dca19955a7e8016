#pragma once
/// \file
/// \brief Private: a radix heap (Ahuja, Mehlhorn, Orlin and Tarjan 1990) on non-negative float keys, the
/// priority queue of the 2D heuristic's A*, whose keys never fall below the last one popped (a consistent
/// heuristic's f is monotone).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace trav::planners::detail
{
    /// \brief A monotone min-priority queue of (key, value) pairs, key a non-negative finite float.
    ///
    /// A non-negative float orders like its bit pattern read as an unsigned integer, so the 32-bit radix heap
    /// applies: bucket 0 holds keys equal to the last key popped, bucket b > 0 those whose highest bit that
    /// differs from it is bit b - 1. push() is O(1); pop() redistributes the lowest non-empty bucket when
    /// bucket 0 is empty, each entry moving down at most 32 times in all. It replaced a 4-ary heap whose
    /// siftDown alone was ~20 % of a typical car query (docs/BENCHMARKS.md).
    ///
    /// A key below the last key popped (a float rounding of g + h, a few ulps) is queued at the last key:
    /// the order is then off by those ulps, which the heuristic's relative slack (ObstacleHeuristic.cpp)
    /// covers.
    class MonotoneQueue
    {
    public:
        struct Entry
        {
            float key;
            int value;
        };

        bool empty() const
        {
            return size_ == 0;
        }
        std::size_t size() const
        {
            return size_;
        }
        /// \brief Forgets every entry; the next keys may start anywhere (>= 0).
        void clear()
        {
            for (std::vector<Entry> &bucket : buckets_)
                bucket.clear();
            size_ = 0;
            last_ = 0;
        }
        void push(float key, int value)
        {
            std::uint32_t bits = bitsOf(key);
            if (bits < last_)
                bits = last_;
            buckets_[bucketOf(bits)].push_back({floatOf(bits), value});
            ++size_;
        }
        /// \brief Removes and returns an entry of the smallest key. Requires !empty().
        Entry pop()
        {
            if (buckets_[0].empty())
                refill();
            const Entry top = buckets_[0].back();
            buckets_[0].pop_back();
            --size_;
            return top;
        }
        /// \brief Moves every entry, in no order, to the end of `out` and empties the queue (to queue them again
        /// with other keys through rebuild()).
        void drainInto(std::vector<Entry> &out)
        {
            for (std::vector<Entry> &bucket : buckets_)
            {
                out.insert(out.end(), bucket.begin(), bucket.end());
                bucket.clear();
            }
            size_ = 0;
            last_ = 0;
        }
        /// \brief Replaces the content with `entries` (any keys >= 0), spread over the buckets relative to their
        /// smallest key, so that the next pops do not redistribute all of them at once.
        void rebuild(const std::vector<Entry> &entries)
        {
            clear();
            if (entries.empty())
                return;
            std::uint32_t smallest = bitsOf(entries.front().key);
            for (const Entry &e : entries)
                smallest = std::min(smallest, bitsOf(e.key));
            last_ = smallest;
            for (const Entry &e : entries)
                buckets_[bucketOf(bitsOf(e.key))].push_back(e);
            size_ = entries.size();
        }

    private:
        static std::uint32_t bitsOf(float key)
        {
            std::uint32_t bits = 0;
            std::memcpy(&bits, &key, sizeof bits);
            return bits;
        }
        static float floatOf(std::uint32_t bits)
        {
            float key = 0.0F;
            std::memcpy(&key, &bits, sizeof key);
            return key;
        }
        std::size_t bucketOf(std::uint32_t bits) const
        {
            const std::uint32_t diff = bits ^ last_;
            return diff == 0 ? 0 : static_cast<std::size_t>(32 - __builtin_clz(diff));
        }
        void refill()
        {
            std::size_t b = 1;
            while (buckets_[b].empty())
                ++b;
            std::vector<Entry> &source = buckets_[b];
            std::uint32_t smallest = bitsOf(source.front().key);
            for (const Entry &e : source)
                smallest = std::min(smallest, bitsOf(e.key));
            last_ = smallest;
            for (const Entry &e : source)
                buckets_[bucketOf(bitsOf(e.key))].push_back(e);  // always a lower bucket than b
            source.clear();
        }

        std::vector<Entry> buckets_[33];
        std::size_t size_ = 0;
        std::uint32_t last_ = 0;
    };
}  // namespace trav::planners::detail
