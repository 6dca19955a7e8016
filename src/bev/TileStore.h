#pragma once
/// \file
/// \brief (private) The SweepFuser's voxels, grouped into square tiles of 16 x 16 voxel columns in the odom
/// frame. Each tile holds its voxels contiguously with a small open-addressing index of its own, so that a
/// sweep's points, sorted by tile, are merged tile by tile, and the BEV's cells are filled tile by tile.
/// Expired voxels (too old, too far) are skipped at once and removed lazily: a tile that may hold some is
/// compacted every few sweeps (staggered), and whenever the store must make room; a tile with no live
/// voxel, or entirely out of range, is dropped whole.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace trav::bev::detail
{
    constexpr int kTileColumnBits = 4;
    /// \brief Voxel columns per tile side.
    constexpr int kTileColumns = 1 << kTileColumnBits;

    /// \brief One voxel of the fused cloud, in the odom frame (32 bytes).
    struct Voxel
    {
        std::uint32_t local_key = 0;  ///< column in the tile (2 x 4 bits) and z index (24 bits)
        float x = 0.0f;               ///< mean position of its points [m]
        float y = 0.0f;
        float z = 0.0f;
        std::uint16_t b = 0;  ///< mean colour of its coloured points, times 256 (8.8 fixed point)
        std::uint16_t g = 0;
        std::uint16_t r = 0;
        std::uint8_t camera = 255;          ///< kNoCamera, one camera's index, or kFusedColour
        std::uint8_t unused = 0;
        std::uint16_t points = 0;           ///< points merged (saturates at 65535)
        std::uint16_t coloured_points = 0;  ///< coloured points merged (saturates at 65535)
        std::uint32_t last_sweep = 0;       ///< the sweep that last added a point
    };

    /// \brief What makes a voxel live: seen in sweep `keep_from` or later, within `radius2` (squared,
    /// horizontally) of `centre` (the vehicle at the last add()).
    struct Liveness
    {
        std::uint32_t keep_from = 1;
        Eigen::Vector2f centre = Eigen::Vector2f::Zero();
        float radius2 = 0.0f;

        bool isLive(const Voxel &v) const
        {
            const float dx = v.x - centre.x();
            const float dy = v.y - centre.y();
            return (v.last_sweep >= keep_from) & (dx * dx + dy * dy <= radius2);  // & : no branch
        }
    };

    /// \brief Where a point goes: its tile and its key within the tile.
    struct VoxelAddress
    {
        std::int64_t tx = 0;  ///< the tile covers [tx, tx + 1) * tile size in x
        std::int64_t ty = 0;
        std::uint32_t local_key = 0;
    };

    /// \brief A tile: voxels in insertion order, and an index from local key to position.
    struct Tile
    {
        std::int64_t tx = 0;
        std::int64_t ty = 0;
        std::uint32_t newest_sweep = 0;  ///< the newest last_sweep of its voxels
        std::uint32_t oldest_sweep = 0;  ///< at most the oldest last_sweep of its voxels (exact when compacted)
        std::uint32_t phase = 0;         ///< staggers the compactions of the tiles
        int slot_bits = 0;               ///< slots.size() == 1 << slot_bits (0: no index yet)
        std::vector<Voxel> voxels;
        std::vector<std::uint32_t> slots;  ///< position + 1 in `voxels`, 0 = empty
    };

    class TileStore
    {
    public:
        TileStore(double voxel_size, std::size_t max_voxels, double crop_radius);

        /// \brief The address of odom point `p`; false when it is out of range (beyond 2^35 voxels
        /// horizontally or 2^23 vertically).
        bool addressOf(const Eigen::Vector3f &p, VoxelAddress &address) const;
        /// \brief The tile at (tx, ty), created when absent. The reference is valid until the next call
        /// that adds or removes tiles.
        Tile &tileAt(std::int64_t tx, std::int64_t ty);
        /// \brief The voxel of `tile` with `local_key`: found (reset first when it had expired under
        /// `live`), or added; nullptr when absent and the store is full. Marks it seen in `sweep`.
        Voxel *voxelIn(Tile &tile, std::uint32_t local_key, const Liveness &live, std::uint32_t sweep);
        /// \brief Starts loading the index slot of `local_key` (call a few points ahead of voxelIn()).
        void prefetchSlot(const Tile &tile, std::uint32_t local_key) const;
        /// \brief Starts loading the voxel the first slot of `local_key` points to (after prefetchSlot()).
        void prefetchVoxel(const Tile &tile, std::uint32_t local_key) const;

        /// \brief Drops dead tiles and compacts the tiles due in this sweep.
        void maintain(const Liveness &live, std::uint32_t sweep);
        /// \brief Removes every expired voxel now.
        void compactAll(const Liveness &live);
        /// \brief Counts the live voxels by age (sweep - last_sweep), for ages below `ages.size()`.
        void countByAge(const Liveness &live, std::uint32_t sweep, std::vector<std::size_t> &ages) const;

        const std::vector<Tile> &tiles() const
        {
            return tiles_;
        }
        double tileSize() const
        {
            return tile_size_;
        }
        /// \brief Voxels stored, live or expired (at most max_voxels).
        std::size_t stored() const
        {
            return stored_;
        }
        std::size_t maxVoxels() const
        {
            return max_voxels_;
        }
        void clear();
        std::size_t memoryBytes() const;
        std::size_t memoryBound() const;

    private:
        Voxel *findOrAdd(Tile &tile, std::uint32_t local_key);
        void compact(Tile &tile, const Liveness &live);
        void rebuildIndex(Tile &tile);
        bool outOfRange(const Tile &tile, const Liveness &live) const;
        bool mayHoldExpired(const Tile &tile, const Liveness &live) const;
        void dropTileAt(std::size_t position);

        double inverse_voxel_;
        double tile_size_;
        std::size_t max_voxels_;
        std::size_t max_tiles_;
        std::size_t stored_ = 0;
        std::vector<Tile> tiles_;
        std::unordered_map<std::uint64_t, std::uint32_t> tile_of_key_;  ///< tile key -> position in tiles_
    };
}  // namespace trav::bev::detail
