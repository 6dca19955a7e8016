#include "TileStore.h"

#include <algorithm>
#include <cmath>

namespace trav::bev::detail
{
    namespace
    {
        constexpr int kMinSlotBits = 7;                 ///< 128 slots
        constexpr std::size_t kMinVoxelCapacity = 64;   ///< a tile keeps at most this much spare room
        constexpr std::uint32_t kCompactEvery = 8;      ///< sweeps between two compactions of a tile
        constexpr std::int64_t kMaxColumnIndex = std::int64_t{1} << 35;  ///< |x| / voxel_size
        constexpr int kZBits = 32 - 2 * kTileColumnBits;
        constexpr std::int64_t kZBias = std::int64_t{1} << (kZBits - 1);  ///< z index range [-2^23, 2^23)
        constexpr std::int64_t kTileBias = std::int64_t{1} << 31;

        /// floor(value) for |value| < 2^62, without a call to the C library's floor().
        std::int64_t floorToInt(double value)
        {
            const auto truncated = static_cast<std::int64_t>(value);
            return truncated - (value < static_cast<double>(truncated) ? 1 : 0);
        }

        /// floor(column / kTileColumns).
        std::int64_t tileOfColumn(std::int64_t column)
        {
            return column >= 0 ? column >> kTileColumnBits : -((-column - 1) >> kTileColumnBits) - 1;
        }

        std::uint64_t tileKey(std::int64_t tx, std::int64_t ty)
        {
            return (static_cast<std::uint64_t>(tx + kTileBias) << 32) | static_cast<std::uint64_t>(ty + kTileBias);
        }

        std::size_t slotOf(std::uint32_t local_key, int bits)
        {
            return static_cast<std::size_t>((local_key * 0x9E3779B1u) >> (32 - bits));
        }

        void prefetch(const void *address)
        {
#if defined(__GNUC__)
            __builtin_prefetch(address, 1);
#else
            (void)address;
#endif
        }

        int log2Ceil(std::size_t value)
        {
            int bits = 0;
            while ((std::size_t{1} << bits) < value)
                ++bits;
            return bits;
        }

        /// Index slots for `voxels` voxels: a quarter full after a rebuild, rebuilt when half full.
        int slotBitsFor(std::size_t voxels)
        {
            return std::max(kMinSlotBits, log2Ceil(4 * voxels));
        }
    }  // namespace

    TileStore::TileStore(double voxel_size, std::size_t max_voxels, double crop_radius)
        : inverse_voxel_(1.0 / voxel_size), tile_size_(voxel_size * kTileColumns), max_voxels_(max_voxels)
    {
        const auto per_side = static_cast<std::size_t>(std::ceil(2.0 * crop_radius / tile_size_)) + 2;
        max_tiles_ = per_side * per_side;
    }

    bool TileStore::addressOf(const Eigen::Vector3f &p, VoxelAddress &address) const
    {
        const double fx = p.x() * inverse_voxel_;
        const double fy = p.y() * inverse_voxel_;
        const double fz = p.z() * inverse_voxel_;
        const auto max_column = static_cast<double>(kMaxColumnIndex);
        const auto z_bias = static_cast<double>(kZBias);
        if (!(std::fabs(fx) < max_column && std::fabs(fy) < max_column && fz >= -z_bias && fz < z_bias))
            return false;
        const std::int64_t ix = floorToInt(fx);
        const std::int64_t iy = floorToInt(fy);
        const std::int64_t iz = floorToInt(fz);
        address.tx = tileOfColumn(ix);
        address.ty = tileOfColumn(iy);
        const std::int64_t cx = ix - address.tx * kTileColumns;
        const std::int64_t cy = iy - address.ty * kTileColumns;
        address.local_key =
            static_cast<std::uint32_t>(cx | (cy << kTileColumnBits) | ((iz + kZBias) << (2 * kTileColumnBits)));
        return true;
    }

    Tile &TileStore::tileAt(std::int64_t tx, std::int64_t ty)
    {
        const std::uint64_t key = tileKey(tx, ty);
        const auto found = tile_of_key_.find(key);
        if (found != tile_of_key_.end())
            return tiles_[found->second];
        tile_of_key_.emplace(key, static_cast<std::uint32_t>(tiles_.size()));
        Tile &tile = tiles_.emplace_back();
        tile.tx = tx;
        tile.ty = ty;
        tile.oldest_sweep = ~std::uint32_t{0};
        tile.phase = static_cast<std::uint32_t>((key * 0x9E3779B97F4A7C15ULL) >> 61) % kCompactEvery;
        return tile;
    }

    Voxel *TileStore::voxelIn(Tile &tile, std::uint32_t local_key, const Liveness &live, std::uint32_t sweep)
    {
        Voxel *voxel = findOrAdd(tile, local_key);
        if (voxel == nullptr)
            return nullptr;
        if (voxel->points != 0 && !live.isLive(*voxel))
            *voxel = Voxel{local_key};
        voxel->last_sweep = sweep;
        tile.newest_sweep = sweep;
        tile.oldest_sweep = std::min(tile.oldest_sweep, sweep);
        return voxel;
    }

    void TileStore::prefetchSlot(const Tile &tile, std::uint32_t local_key) const
    {
        if (tile.slot_bits != 0)
            prefetch(&tile.slots[slotOf(local_key, tile.slot_bits)]);
    }

    void TileStore::prefetchVoxel(const Tile &tile, std::uint32_t local_key) const
    {
        if (tile.slot_bits == 0)
            return;
        const std::uint32_t position = tile.slots[slotOf(local_key, tile.slot_bits)];
        if (position != 0)
            prefetch(&tile.voxels[position - 1]);
    }

    Voxel *TileStore::findOrAdd(Tile &tile, std::uint32_t local_key)
    {
        if (tile.slot_bits == 0)
            rebuildIndex(tile);
        const std::size_t mask = tile.slots.size() - 1;
        std::size_t slot = slotOf(local_key, tile.slot_bits);
        for (; tile.slots[slot] != 0; slot = (slot + 1) & mask)
        {
            Voxel &voxel = tile.voxels[tile.slots[slot] - 1];
            if (voxel.local_key == local_key)
                return &voxel;
        }
        if (stored_ >= max_voxels_)
            return nullptr;
        if (2 * (tile.voxels.size() + 1) > tile.slots.size())
        {
            rebuildIndex(tile);
            return findOrAdd(tile, local_key);
        }
        tile.voxels.push_back(Voxel{local_key});
        tile.slots[slot] = static_cast<std::uint32_t>(tile.voxels.size());
        ++stored_;
        return &tile.voxels.back();
    }

    void TileStore::rebuildIndex(Tile &tile)
    {
        tile.slot_bits = slotBitsFor(tile.voxels.size() + 1);
        tile.slots.assign(std::size_t{1} << tile.slot_bits, 0);
        const std::size_t mask = tile.slots.size() - 1;
        for (std::size_t i = 0; i < tile.voxels.size(); ++i)
        {
            std::size_t slot = slotOf(tile.voxels[i].local_key, tile.slot_bits);
            while (tile.slots[slot] != 0)
                slot = (slot + 1) & mask;
            tile.slots[slot] = static_cast<std::uint32_t>(i + 1);
        }
    }

    void TileStore::compact(Tile &tile, const Liveness &live)
    {
        const std::size_t before = tile.voxels.size();
        tile.voxels.erase(std::remove_if(tile.voxels.begin(), tile.voxels.end(),
                                         [&](const Voxel &v) { return !live.isLive(v); }),
                          tile.voxels.end());
        stored_ -= before - tile.voxels.size();
        if (tile.voxels.capacity() > 2 * tile.voxels.size() + kMinVoxelCapacity)
            std::vector<Voxel>(tile.voxels.begin(), tile.voxels.end()).swap(tile.voxels);
        tile.newest_sweep = 0;
        tile.oldest_sweep = ~std::uint32_t{0};
        for (const Voxel &v : tile.voxels)
        {
            tile.newest_sweep = std::max(tile.newest_sweep, v.last_sweep);
            tile.oldest_sweep = std::min(tile.oldest_sweep, v.last_sweep);
        }
        rebuildIndex(tile);
    }

    bool TileStore::outOfRange(const Tile &tile, const Liveness &live) const
    {
        const double x0 = static_cast<double>(tile.tx) * tile_size_;
        const double y0 = static_cast<double>(tile.ty) * tile_size_;
        const double dx = std::max({0.0, x0 - live.centre.x(), live.centre.x() - (x0 + tile_size_)});
        const double dy = std::max({0.0, y0 - live.centre.y(), live.centre.y() - (y0 + tile_size_)});
        return dx * dx + dy * dy > live.radius2;
    }

    bool TileStore::mayHoldExpired(const Tile &tile, const Liveness &live) const
    {
        if (tile.oldest_sweep < live.keep_from)
            return true;
        // Out of range somewhere when its farthest corner is.
        const double x0 = static_cast<double>(tile.tx) * tile_size_;
        const double y0 = static_cast<double>(tile.ty) * tile_size_;
        const double dx = std::max(std::fabs(x0 - live.centre.x()), std::fabs(x0 + tile_size_ - live.centre.x()));
        const double dy = std::max(std::fabs(y0 - live.centre.y()), std::fabs(y0 + tile_size_ - live.centre.y()));
        return dx * dx + dy * dy > live.radius2;
    }

    void TileStore::dropTileAt(std::size_t position)
    {
        stored_ -= tiles_[position].voxels.size();
        tile_of_key_.erase(tileKey(tiles_[position].tx, tiles_[position].ty));
        if (position + 1 != tiles_.size())
        {
            tiles_[position] = std::move(tiles_.back());
            tile_of_key_[tileKey(tiles_[position].tx, tiles_[position].ty)] = static_cast<std::uint32_t>(position);
        }
        tiles_.pop_back();
    }

    void TileStore::maintain(const Liveness &live, std::uint32_t sweep)
    {
        for (std::size_t i = tiles_.size(); i-- > 0;)
        {
            Tile &tile = tiles_[i];
            if (tile.newest_sweep < live.keep_from || outOfRange(tile, live))
                dropTileAt(i);
            else if ((sweep + tile.phase) % kCompactEvery == 0 && mayHoldExpired(tile, live))
                compact(tile, live);
        }
    }

    void TileStore::compactAll(const Liveness &live)
    {
        for (std::size_t i = tiles_.size(); i-- > 0;)
        {
            if (mayHoldExpired(tiles_[i], live))
                compact(tiles_[i], live);
            if (tiles_[i].voxels.empty())
                dropTileAt(i);
        }
    }

    void TileStore::countByAge(const Liveness &live, std::uint32_t sweep, std::vector<std::size_t> &ages) const
    {
        std::fill(ages.begin(), ages.end(), 0);
        for (const Tile &tile : tiles_)
            for (const Voxel &v : tile.voxels)
                if (live.isLive(v) && sweep - v.last_sweep < ages.size())
                    ++ages[sweep - v.last_sweep];
    }

    void TileStore::clear()
    {
        tiles_.clear();
        tile_of_key_.clear();
        stored_ = 0;
    }

    std::size_t TileStore::memoryBytes() const
    {
        std::size_t bytes = tiles_.capacity() * sizeof(Tile);
        for (const Tile &tile : tiles_)
            bytes += tile.voxels.capacity() * sizeof(Voxel) + tile.slots.capacity() * sizeof(std::uint32_t);
        // The tile map: a node (key, value, hash, next pointer) per tile and a bucket pointer per bucket.
        constexpr std::size_t kMapNode = 32;
        return bytes + tile_of_key_.size() * kMapNode + tile_of_key_.bucket_count() * sizeof(void *);
    }

    std::size_t TileStore::memoryBound() const
    {
        // Per tile: voxel capacity <= 2 * size + kMinVoxelCapacity (vector doubling, shrunk when compacted);
        // index slots < 8 * (size + 1) and >= 1 << kMinSlotBits. The tiles: at most those that touch the crop
        // disc; the tiles_ vector's capacity at most twice that; the map: a node and about two buckets each.
        const std::size_t per_voxel = 2 * sizeof(Voxel) + 8 * sizeof(std::uint32_t);
        const std::size_t per_tile = 2 * sizeof(Tile) + kMinVoxelCapacity * sizeof(Voxel) +
                                     ((std::size_t{1} << kMinSlotBits) + 8) * sizeof(std::uint32_t) + 32 +
                                     4 * sizeof(void *);
        return max_voxels_ * per_voxel + max_tiles_ * per_tile;
    }
}  // namespace trav::bev::detail
